<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 16: a cycle of 'base' links: c1 -> c2 -> c3 -> c1 -->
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
      <link role="base" to="c2"/>
    </record>
    <record id="c2" type="t.case">
      <link role="base" to="c3"/>
    </record>
    <record id="c3" type="t.case">
      <link role="base" to="c1"/>
    </record>
  </table>
</fesdb>
