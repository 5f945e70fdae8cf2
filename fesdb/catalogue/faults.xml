<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types of the fault modes (fes.systems.faults). A fault record links to the block it
    acts on with a target role, starts at onset (at a major step), happens in a run where enable is 1,
    and carries the parameters of its mode, any of which may be uncertain (drawn per run). Several faults
    may target one block. Actuator faults follow the ADDSAFE scenarios (S1.1 liquid jamming, S1.2 solid
    jamming, S1.3 disconnection, OFC, runaway); sensor faults come in one type per mode and dimension of
    the measured signal, so that their sizes are written in the signal's units.</description>
  <catalogue>
    <description>Fault modes of actuators and sensors.</description>

    <type name="fault.actuator.liquid_jam">
      <description>Liquid jamming (ADDSAFE S1.1): a bias on the actuator's in-loop rod position sensor.
        The loop servoes the sensed position, so the surface settles at the command minus the bias while the
        loop sees no error.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="angle" default="0">
        <description>Bias added to the rod sensor reading; the surface settles this much below the
          command.</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.solid_jam">
      <description>Solid jamming (ADDSAFE S1.2): rod and surface stuck, commands have no effect. Stuck
        where they are at onset, or driven at the rate limit to a given position and stuck there.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="jam_at" kind="text" default="onset" choices="onset position">
        <description>onset: stuck at the position reached at onset; position: moves at the rate limit to
          the parameter position, then stuck.</description>
      </parameter>
      <parameter name="position" dimension="angle" default="0">
        <description>Jam position, with jam_at = position; within the actuator's limits.</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.disconnection">
      <description>Disconnection (ADDSAFE S1.3): the surface is detached from the rod. The rod and its
        sensor keep following the command; the surface floats towards its aerodynamic trail position with
        the actuator's float dynamics (float_frequency, float_damping), within its stops.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="trail_position" dimension="angle" default="0">
        <description>Aerodynamic trail (zero hinge moment) position the free surface floats to.</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.ofc_liquid">
      <description>Liquid oscillatory failure (OFC): a sinusoid amplitude sin(2 pi frequency (t - onset)
        + phase) added to the servo-loop signal, at the rod sensor or at the servo current. The surface
        oscillates at the injected frequency about its commanded position, as the loop filters the sinusoid.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="location" kind="text" default="sensor" choices="sensor current">
        <description>Where the oscillation enters the servo loop: sensor (the rod position sensor
          reading) or current (the servo current).</description>
      </parameter>
      <parameter name="amplitude" dimension="angle" default="0" min="0">
        <description>Amplitude of the sinusoid at the rod sensor (location sensor).</description>
      </parameter>
      <parameter name="current_amplitude" dimension="current" default="0" min="0">
        <description>Amplitude of the sinusoid in the servo current (location current).</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Frequency of the oscillation.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Phase of the sinusoid at onset (0: it starts from zero, without a jump).</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.ofc_solid">
      <description>Solid oscillatory failure (OFC): the servo-loop signal replaced by a sinusoid: the
        rod sensor reads its last healthy value plus the sinusoid, or the servo current is the sinusoid. The
        loop is open: the rod moves by the integral of the valve's rate.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="location" kind="text" default="sensor" choices="sensor current">
        <description>Where the oscillation enters the servo loop: sensor (the rod position sensor
          reading) or current (the servo current).</description>
      </parameter>
      <parameter name="amplitude" dimension="angle" default="0" min="0">
        <description>Amplitude of the sinusoid at the rod sensor (location sensor).</description>
      </parameter>
      <parameter name="current_amplitude" dimension="current" default="0" min="0">
        <description>Amplitude of the sinusoid in the servo current (location current).</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Frequency of the oscillation.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Phase of the sinusoid at onset (0: it starts from zero, without a jump).</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.runaway">
      <description>Runaway (hardover): the servo current is driven to a constant, so the surface runs to
        a stop at the given rate (at most the rate limit) and stays there.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="direction" dimension="dimensionless" default="1" min="-1" max="1">
        <description>+1: towards position_max, -1: towards position_min (a choice uncertainty picks one
          per run).</description>
      </parameter>
      <parameter name="rate" dimension="angular_rate" default="0" min="0">
        <description>Speed of the runaway (0: the rate limit of the actuator at its hydraulic supply).</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.actuator.effectiveness">
      <description>Loss of effectiveness: the surface moves as commanded, but only a fraction of its
        deflection acts on the aircraft (a damaged or partly lost panel). The surface and rod positions read
        normally.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="effectiveness" dimension="dimensionless" default="0.5" min="0" max="1">
        <description>Fraction of the deflection that acts (1: healthy, 0: none).</description>
      </parameter>
      <role name="target" types="actuator.servo" max="1">
        <description>The actuator (an actuator.servo record) the fault acts on.</description>
      </role>
    </type>

    <type name="fault.sensor.stuck">
      <description>A stuck (frozen) sensor: the reading keeps its last value before onset, whatever the
        signal does. Any dimension.</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <role name="target" types="sensor.* actuator.servo" max="1">
        <description>The sensor the fault acts on (a sensor.* record). An angle sensor fault may target
          an actuator, where it acts on the in-loop rod sensor and so moves the surface.</description>
      </role>
    </type>

    <type name="fault.sensor.bias.angle">
      <description>A bias: a constant added to the reading from onset. For a sensor of an angle
        (attitudes, alpha, beta, surface and rod positions).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="angle" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.angle actuator.servo" max="1">
        <description>The sensor the fault acts on (a sensor.angle record). An angle sensor fault may
          target an actuator, where it acts on the in-loop rod sensor and so moves the surface.</description>
      </role>
    </type>

    <type name="fault.sensor.bias.angular_rate">
      <description>A bias: a constant added to the reading from onset. For a sensor of an angular rate
        (body rates).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="angular_rate" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.angular_rate" max="1">
        <description>The sensor the fault acts on (a sensor.angular_rate record).</description>
      </role>
    </type>

    <type name="fault.sensor.bias.dimensionless">
      <description>A bias: a constant added to the reading from onset. For a sensor of a dimensionless
        signal (load factors in g, Mach number).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="dimensionless" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.dimensionless" max="1">
        <description>The sensor the fault acts on (a sensor.dimensionless record).</description>
      </role>
    </type>

    <type name="fault.sensor.bias.speed">
      <description>A bias: a constant added to the reading from onset. For a sensor of a speed
        (airspeed).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="speed" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.speed" max="1">
        <description>The sensor the fault acts on (a sensor.speed record).</description>
      </role>
    </type>

    <type name="fault.sensor.bias.length">
      <description>A bias: a constant added to the reading from onset. For a sensor of a length
        (altitude).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="length" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.length" max="1">
        <description>The sensor the fault acts on (a sensor.length record).</description>
      </role>
    </type>

    <type name="fault.sensor.bias.current">
      <description>A bias: a constant added to the reading from onset. For a sensor of an electric
        current (servo currents).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="bias" dimension="current" default="0">
        <description>The bias.</description>
      </parameter>
      <role name="target" types="sensor.current" max="1">
        <description>The sensor the fault acts on (a sensor.current record).</description>
      </role>
    </type>

    <type name="fault.sensor.drift.angle">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of an angle (attitudes, alpha, beta, surface and rod positions).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="angle" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.angle actuator.servo" max="1">
        <description>The sensor the fault acts on (a sensor.angle record). An angle sensor fault may
          target an actuator, where it acts on the in-loop rod sensor and so moves the surface.</description>
      </role>
    </type>

    <type name="fault.sensor.drift.angular_rate">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of an angular rate (body rates).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="angular_rate" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.angular_rate" max="1">
        <description>The sensor the fault acts on (a sensor.angular_rate record).</description>
      </role>
    </type>

    <type name="fault.sensor.drift.dimensionless">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of a dimensionless signal (load factors in g, Mach number).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="dimensionless" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.dimensionless" max="1">
        <description>The sensor the fault acts on (a sensor.dimensionless record).</description>
      </role>
    </type>

    <type name="fault.sensor.drift.speed">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of a speed (airspeed).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="speed" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.speed" max="1">
        <description>The sensor the fault acts on (a sensor.speed record).</description>
      </role>
    </type>

    <type name="fault.sensor.drift.length">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of a length (altitude).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="length" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.length" max="1">
        <description>The sensor the fault acts on (a sensor.length record).</description>
      </role>
    </type>

    <type name="fault.sensor.drift.current">
      <description>A drift: a bias growing linearly from onset, by drift every drift_time. For a sensor
        of an electric current (servo currents).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="drift" dimension="current" default="0">
        <description>Growth of the bias over drift_time.</description>
      </parameter>
      <parameter name="drift_time" dimension="time" default="1" min="0">
        <description>Time over which the bias grows by drift.</description>
      </parameter>
      <role name="target" types="sensor.current" max="1">
        <description>The sensor the fault acts on (a sensor.current record).</description>
      </role>
    </type>

    <type name="fault.sensor.noise.angle">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of an angle (attitudes,
        alpha, beta, surface and rod positions).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="angle" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.angle actuator.servo" max="1">
        <description>The sensor the fault acts on (a sensor.angle record). An angle sensor fault may
          target an actuator, where it acts on the in-loop rod sensor and so moves the surface.</description>
      </role>
    </type>

    <type name="fault.sensor.noise.angular_rate">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of an angular rate (body
        rates).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="angular_rate" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.angular_rate" max="1">
        <description>The sensor the fault acts on (a sensor.angular_rate record).</description>
      </role>
    </type>

    <type name="fault.sensor.noise.dimensionless">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of a dimensionless signal
        (load factors in g, Mach number).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="dimensionless" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.dimensionless" max="1">
        <description>The sensor the fault acts on (a sensor.dimensionless record).</description>
      </role>
    </type>

    <type name="fault.sensor.noise.speed">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of a speed (airspeed).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="speed" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.speed" max="1">
        <description>The sensor the fault acts on (a sensor.speed record).</description>
      </role>
    </type>

    <type name="fault.sensor.noise.length">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of a length (altitude).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="length" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.length" max="1">
        <description>The sensor the fault acts on (a sensor.length record).</description>
      </role>
    </type>

    <type name="fault.sensor.noise.current">
      <description>A noise increase: extra white noise on the reading from onset, from its own random
        stream (on even in a nominal run, since it is the fault). For a sensor of an electric current (servo
        currents).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="sigma" dimension="current" default="0" min="0">
        <description>Standard deviation of the noise added to the reading, one sample per sensor hit.</description>
      </parameter>
      <role name="target" types="sensor.current" max="1">
        <description>The sensor the fault acts on (a sensor.current record).</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.angle">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of an angle (attitudes, alpha, beta, surface and rod positions).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="angle" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.angle actuator.servo" max="1">
        <description>The sensor the fault acts on (a sensor.angle record). An angle sensor fault may
          target an actuator, where it acts on the in-loop rod sensor and so moves the surface.</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.angular_rate">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of an angular rate (body rates).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="angular_rate" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.angular_rate" max="1">
        <description>The sensor the fault acts on (a sensor.angular_rate record).</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.dimensionless">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of a dimensionless signal (load factors in g, Mach number).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="dimensionless" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.dimensionless" max="1">
        <description>The sensor the fault acts on (a sensor.dimensionless record).</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.speed">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of a speed (airspeed).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="speed" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.speed" max="1">
        <description>The sensor the fault acts on (a sensor.speed record).</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.length">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of a length (altitude).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="length" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.length" max="1">
        <description>The sensor the fault acts on (a sensor.length record).</description>
      </role>
    </type>

    <type name="fault.sensor.oscillation.current">
      <description>An oscillation: amplitude sin(2 pi frequency (t - onset) + phase) added to the
        reading from onset. For a sensor of an electric current (servo currents).</description>
      <parameter name="onset" dimension="time" default="0" min="0">
        <description>Time the fault starts; it acts from the first major step at or after it.</description>
      </parameter>
      <parameter name="enable" dimension="dimensionless" default="1" min="0" max="1">
        <description>1: the fault happens in this run, 0: the run is healthy. Give it a choice
          uncertainty (values 0 1), or a joint table over several faults' enable, to mix faulty and healthy
          runs or fault types in one batch.</description>
      </parameter>
      <parameter name="amplitude" dimension="current" default="0" min="0">
        <description>Amplitude of the sinusoid.</description>
      </parameter>
      <parameter name="frequency" dimension="frequency" default="1" min="0">
        <description>Its frequency.</description>
      </parameter>
      <parameter name="phase" dimension="angle" default="0">
        <description>Its phase at onset.</description>
      </parameter>
      <role name="target" types="sensor.current" max="1">
        <description>The sensor the fault acts on (a sensor.current record).</description>
      </role>
    </type>
  </catalogue>
</fesdb>
