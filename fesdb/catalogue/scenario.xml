<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types that compose a simulation: scenarios and groups of records.</description>
  <catalogue>
    <type name="scenario">
      <description>A simulation: the records that make up its graph (member links; a group stands for its
        members), the scenario it builds on (extends: members and parameters inherited, this record's
        parameters win), its initial condition (initial: a record with a registered initialiser, e.g. a
        trim), the base step, the duration and the signals to log. A port link MEMBER.PORT rewires the input
        PORT of a member (a pilot input in place of the control law's command).</description>
      <parameter name="base_step" dimension="time" default="0.01" min="0.0001" max="1">
        <description>The engine's fixed base step; every sample time is an integer multiple of it.</description>
      </parameter>
      <parameter name="duration" dimension="time" default="60" min="0">
        <description>Simulated time.</description>
      </parameter>
      <parameter name="log" kind="text" default="">
        <description>Signals block.port logged by default (glob patterns allowed).</description>
      </parameter>
      <parameter name="decimation" default="1" min="1" integer="1">
        <description>Log every Nth base step.</description>
      </parameter>
      <parameter name="abstract" default="0" min="0" max="1" integer="1">
        <description>1: a base that other scenarios extend, not a scenario to run (fes scenarios does not
          list it). Read from the record itself, not inherited.</description>
      </parameter>
      <role name="member" acyclic="1"><description>A record of the graph, or a group of them.</description></role>
      <role name="extends" types="scenario" max="1" acyclic="1"><description>The scenario this one builds on.</description></role>
      <role name="initial" types="initial.*" max="1"><description>The initial condition (a trim).</description></role>
      <role name="requirement" types="requirement"><description>The requirement record scoring designs on this scenario.</description></role>
      <role name="source" types="reference.document"><description>A document the scenario comes from.</description></role>
    </type>
    <type name="group">
      <description>A named set of records (member links) that scenarios include as one member: the closed
        loop of an aircraft, its sensors, its actuators.</description>
      <role name="member" acyclic="1"><description>A record of the group, or another group.</description></role>
    </type>
  </catalogue>
</fesdb>
