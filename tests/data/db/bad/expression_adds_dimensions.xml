<?xml version="1.0" encoding="UTF-8"?>
<!-- expect 29: s1.gain: expression 'time_constant + mass' joins time and mass in '+' -->
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="corpus-1">
  <catalogue>
    <type name="t.servo">
      <parameter name="time_constant" dimension="time" min="0.001" max="10"/>
      <parameter name="rate_limit" dimension="angular_rate" default="1"/>
      <parameter name="gain" default="1"/>
      <parameter name="grade" kind="text" choices="transport subscale" default="transport"/>
      <parameter name="mass" dimension="mass" default="1000" min="1"/>
      <parameter name="xcg" default="0.25"/>
      <parameter name="k" default="1"/>
      <parameter name="j" default="1"/>
      <parameter name="M" shape="3 3" default="0"/>
      <input name="command" unit="rad"/>
      <input name="distance" unit="m"/>
      <output name="position" unit="rad" feedthrough=""/>
      <output name="rate" unit="rad/s"/>
      <role name="source"/>
    </type>
    <type name="t.matrix">
      <parameter name="A" shape="n n"/>
      <parameter name="B" shape="n m"/>
    </type>
  </catalogue>
  <table name="t">
    <record id="s1" type="t.servo">
      <parameter name="time_constant" value="0.1" unit="s"/>
      <parameter name="gain" expr="time_constant + mass"/>
    </record>
  </table>
</fesdb>
