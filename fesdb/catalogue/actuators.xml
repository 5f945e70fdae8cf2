<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types of the actuation chain: servo loops from the flight control computer to the
    control surfaces and the engines.</description>
  <catalogue>
    <type name="actuator.servo">
      <description>Servo loop from the flight control computer (FCC) to one control surface or engine
        (fes.systems.actuator): the command after a transport delay; the in-loop rod position sensor; the
        servo current, proportional to command minus sensed rod and saturated at current_max; the servo valve,
        whose rate at full current is the rate limit (times the square root of the hydraulic supply); the rod
        stops at position_min and position_max (which may be dissymmetric); the surface, rigidly on the rod
        until a disconnection. Unsaturated, the loop is the first-order lag time_constant. A held block: it
        changes at major steps only, stepping the linear loop exactly over each step and limiting each
        step's travel to the rate limit. It starts at rest at the operating point of position. Faults
        (fault.actuator.*, and angle sensor faults on the rod sensor) target it. Positive deflections follow
        RCAM: aileron and tailplane trailing edge down, rudder trailing edge left, throttle opening.</description>
      <parameter name="time_constant" dimension="time" min="0.001" max="20">
        <description>Time constant of the first-order lag of the servo loop (s).</description>
      </parameter>
      <parameter name="rate_limit" dimension="angular_rate" min="0.0001" max="20">
        <description>Largest magnitude of the position's rate of change, both directions, at the nominal
          hydraulic supply.</description>
      </parameter>
      <parameter name="position_min" dimension="angle" min="-3.1416" max="3.1416">
        <description>Lower position stop.</description>
      </parameter>
      <parameter name="position_max" dimension="angle" min="-3.1416" max="3.1416">
        <description>Upper position stop.</description>
      </parameter>
      <parameter name="delay" dimension="time" default="0" min="0" max="1">
        <description>Pure transport delay between the command and the servo loop (s): whole steps, and a
          fraction of a step by linear interpolation.</description>
      </parameter>
      <parameter name="current_max" dimension="current" default="0.01" min="1e-6" max="10">
        <description>Servo current at saturation: the valve's full opening, which gives the rate limit (an
          electro-hydraulic servo valve's rated current, 10 mA; uncertain).</description>
      </parameter>
      <parameter name="hydraulic_supply" dimension="dimensionless" default="1" min="0.01" max="2">
        <description>Hydraulic supply pressure over its nominal value. Valve flow grows as its square
          root, so the loop bandwidth and the rate limit scale with sqrt(hydraulic_supply).</description>
      </parameter>
      <parameter name="grade" kind="text" choices="transport subscale custom" default="transport">
        <description>Sensor grade of the in-loop rod position sensor (its noise figure, see
          sensor.angle); custom: no noise unless rod_sensor_noise is given.</description>
      </parameter>
      <parameter name="rod_sensor_noise" dimension="angle" default="0" min="0">
        <description>Standard deviation of the rod sensor's white noise, one sample per step, inside the
          loop (0: the grade's figure for a rod sensor). Zero in a nominal run.</description>
      </parameter>
      <parameter name="float_frequency" dimension="frequency" default="2" min="0.01" max="100">
        <description>Natural frequency of the surface floating free after a disconnection (aerodynamic
          hinge-moment stiffness over the surface inertia; an estimate, uncertain).</description>
      </parameter>
      <parameter name="float_damping" dimension="dimensionless" default="0.4" min="0" max="10">
        <description>Damping ratio of the floating surface (an estimate, uncertain).</description>
      </parameter>
      <parameter name="sample_time" dimension="time" default="0" min="0">
        <description>Step of the servo model; a multiple of the base step (0: the base step).</description>
      </parameter>
      <input name="command" unit="rad">
        <description>Position command from the flight control computer.</description>
      </input>
      <output name="position" unit="rad" feedthrough="">
        <description>Effective deflection that acts on the aircraft: the surface angle times its
          effectiveness (1 unless a loss of effectiveness); the engine throttle setting for a throttle
          servo.</description>
      </output>
      <output name="surface" unit="rad" feedthrough="">
        <description>True angle of the surface (what a surface position sensor measures).</description>
      </output>
      <output name="rod" unit="rad" feedthrough="">
        <description>True position of the actuator rod (equal to the surface while connected).</description>
      </output>
      <output name="rod_sensed" unit="rad" feedthrough="">
        <description>Reading of the in-loop rod position sensor, as the FCC sees it.</description>
      </output>
      <output name="current" unit="A" feedthrough="command">
        <description>Servo current after saturation. It reads the command in the same step only where a
          run has a command delay under one step.</description>
      </output>
      <role name="source" types="reference.document">
        <description>The document the record's figures come from (a reference.document).</description>
      </role>
    </type>
  </catalogue>
</fesdb>
