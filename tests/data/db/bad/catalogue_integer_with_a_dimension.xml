<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 6: an integer parameter is dimensionless -->
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.bad">
      <parameter name="n" dimension="time" default="1" integer="1"/>
    </type>
  </catalogue>
</fesdb>
