<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 6: t.bad.n: default 0.5 is not a whole number -->
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.bad">
      <parameter name="n" default="0.5" integer="1"/>
    </type>
  </catalogue>
</fesdb>
