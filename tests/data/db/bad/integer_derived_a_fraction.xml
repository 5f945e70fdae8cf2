<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 17: c1.count: expression 'level / 2' gives a value that (0.5) is not a whole number -->
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="x">
  <catalogue>
    <type name="t.servo"/>
    <type name="t.case">
      <parameter name="count" default="1" min="0" integer="1"/>
      <parameter name="level" default="0"/>
      <role name="base" types="t.case" max="1" acyclic="1"/>
      <role name="servo" types="t.servo t.other.*"/>
    </type>
  </catalogue>
  <table name="t">

    <record id="c1" type="t.case">
      <parameter name="level" value="1"/>
      <parameter name="count" expr="level / 2"/>
    </record>
  </table>
</fesdb>
