<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 21: c2.count: the parameter is an integer, but it is derived from c1.count -->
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
      <parameter name="count" value="2">
        <uncertainty distribution="choice" values="2 4"/>
      </parameter>
    </record>
    <record id="c2" type="t.case">
      <parameter name="count" expr="c1.count / 2"/>
    </record>
  </table>
</fesdb>
