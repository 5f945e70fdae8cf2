<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 18: 'count' is an integer, but a case gives it a fraction -->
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
      <parameter name="count" value="1"/>
      <parameter name="level" value="0"/>
      <joint name="cases" kind="table" parameters="count level" units="1 1">
        <row>1 0</row>
        <row>2.5 1</row>
      </joint>
    </record>
  </table>
</fesdb>
