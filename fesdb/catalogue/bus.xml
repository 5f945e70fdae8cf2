<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>The measurement and command bus (fes.fdd.bus): the signals an FDD design may read. The
    scenarios' bus records are the contract between the benchmark and the design teams.</description>
  <catalogue>
    <type name="bus">
      <description>A list of signals by their record.port names, one column per signal across the
        parameters below. Sample rate and delay describe the signals as their producers (sensor models,
        control laws) deliver them; FES does not add them again. A design may read only the signals
        marked readable; fault records, onset times and true positions without a sensor are never
        readable.</description>
      <parameter name="signals" kind="text">
        <description>The signals, record.port, separated by spaces.</description>
      </parameter>
      <parameter name="units" kind="text" default="">
        <description>The SI unit of each signal (rad, rad/s, m/s, 1, ...), separated by spaces; empty: all
          dimensionless.</description>
      </parameter>
      <parameter name="readable" dimension="dimensionless" shape="n" min="0" max="1" integer="1">
        <description>Per signal: 1 a design may read it, 0 it may not.</description>
      </parameter>
      <parameter name="sample_rate" dimension="frequency" shape="n" default="0" min="0">
        <description>Per signal: the rate at which its producer refreshes it (0: every base step).</description>
      </parameter>
      <parameter name="delay" dimension="time" shape="n" default="0" min="0">
        <description>Per signal: the transport delay its producer models (sensor and bus delay).</description>
      </parameter>
      <parameter name="conventions" kind="text" default="">
        <description>Per signal: its sign convention, entries separated by semicolons (right wing down
          positive; ...); empty: none stated.</description>
      </parameter>
    </type>
  </catalogue>
</fesdb>
