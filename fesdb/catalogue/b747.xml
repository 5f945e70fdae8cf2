<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.25-1">
  <description>Record types of the seed paper's B747 case (Jaganraj and Velu, IJITEE 8(7), 2019): the
    longitudinal linear plant (fes.aircraft.b747), the altitude-hold autopilot (fes.systems.autopilot), the
    twin-elevator allocation (fes.systems.allocation), the identification case of fes identify
    (fes.analysis.identification) and the settings of the MRFDI and FTFC designs (fes.fdd.mrfdi).</description>
  <catalogue>
    <description>The B747 longitudinal case: plant, autopilot, allocation, identification and MRFDI.</description>

    <type name="aircraft.b747">
      <description>The B747 longitudinal model of Etkin and Reid (cruise at 40,000 ft, Mach 0.8), linear
        about the trim in stability axes: d/dt [u w q theta] = A [u_a w_a q theta] + B [delta_e delta_p],
        with the air-relative u_a = u - gust_u, w_a = w - gust_w (only A's u and w columns are aerodynamic),
        delta_e = elevator + secondary_effectiveness * elevator_secondary (the twin elevator) and altitude
        from the flight path, dh/dt = U0 theta - w. Five continuous states per run, zero at the trim
        (u w q theta and the altitude change); A and B may differ per run.</description>
      <parameter name="A" shape="4 4">
        <description>State matrix, SI (states u, w in m/s, q in rad/s, theta in rad).</description>
      </parameter>
      <parameter name="B" shape="4 2">
        <description>Control matrix, SI: elevator in rad (trailing edge down positive), throttle
          dimensionless (1 is a thrust increment of 0.3 W).</description>
      </parameter>
      <parameter name="airspeed" dimension="speed" min="1">
        <description>Trim true airspeed U0.</description>
      </parameter>
      <parameter name="altitude" dimension="length">
        <description>Trim altitude h0, where the flight starts.</description>
      </parameter>
      <parameter name="secondary_effectiveness" default="1">
        <description>Pitch effectiveness of the secondary elevator per radian, relative to the primary.</description>
      </parameter>
      <parameter name="mach" default="0.8" min="0"><description>Trim Mach number (for reference).</description></parameter>
      <parameter name="density" dimension="density" default="0.3045" min="0"><description>Air density at the trim (for reference).</description></parameter>
      <parameter name="weight" dimension="force" default="2.83176e6" min="0"><description>Weight W (for reference; throttle 1 is 0.3 W).</description></parameter>
      <parameter name="wing_area" dimension="area" default="511" min="0"><description>Wing area S (for reference).</description></parameter>
      <parameter name="cbar" dimension="length" default="8.324" min="0"><description>Mean aerodynamic chord (for reference).</description></parameter>
      <parameter name="pitch_inertia" dimension="inertia" default="0.449e8" min="0"><description>Pitch inertia Iyy (for reference).</description></parameter>
      <input name="elevator" unit="rad"><description>Primary elevator deflection from trim.</description></input>
      <input name="elevator_secondary" unit="rad"><description>Secondary elevator deflection from trim.</description></input>
      <input name="throttle" unit="1"><description>Throttle from trim (the engine's output).</description></input>
      <input name="gust_u" unit="m/s"><description>Gust velocity along body x (a head-wind gust is negative).</description></input>
      <input name="gust_w" unit="m/s"><description>Gust velocity along body z, down positive.</description></input>
      <output name="u" unit="m/s" feedthrough=""><description>Perturbation of the body x velocity over the ground.</description></output>
      <output name="w" unit="m/s" feedthrough=""><description>Perturbation of the body z velocity over the ground.</description></output>
      <output name="q" unit="rad/s" feedthrough=""><description>Pitch rate.</description></output>
      <output name="theta" unit="rad" feedthrough=""><description>Pitch attitude from trim.</description></output>
      <output name="altitude" unit="m" feedthrough=""><description>Altitude: h0 plus the climb since the start.</description></output>
      <output name="airspeed" unit="m/s" feedthrough="gust_u"><description>True airspeed U0 + u - gust_u.</description></output>
      <output name="alpha" unit="rad" feedthrough="gust_w"><description>Angle of attack from trim, (w - gust_w) / U0.</description></output>
      <output name="gamma" unit="rad" feedthrough=""><description>Flight path angle over the ground, theta - w / U0.</description></output>
      <output name="climb_rate" unit="m/s" feedthrough=""><description>dh/dt = U0 theta - w.</description></output>
      <output name="elevator_effective" unit="rad" feedthrough="elevator elevator_secondary">
        <description>The effective elevator delta_e the aircraft feels.</description>
      </output>
      <output name="state" shape="4" unit="1" feedthrough=""><description>[u, w, q, theta], SI.</description></output>
      <output name="state_rate" shape="4" unit="1" feedthrough="elevator elevator_secondary throttle gust_u gust_w">
        <description>d/dt [u, w, q, theta], the plant's exact rates at the major steps (what identification
          regresses on a simulated flight).</description>
      </output>
      <role name="source" types="reference.document"><description>The documents the model comes from.</description></role>
    </type>

    <type name="autopilot.altitude_hold">
      <description>Altitude hold after Etkin and Reid (the seed paper's Figure 1), a discrete control law:
        theta_cmd = clip(k_h e_h + k_hi int(e_h), +-pitch_limit) with e_h = altitude_command - altitude;
        elevator = clip(k_theta e_theta + k_thetai int(e_theta) + k_q q, +-elevator_limit) with e_theta = theta
        - theta_cmd (positive elevator pitches the nose down); throttle = clip(k_v e_v + k_vi int(e_v),
        +-throttle_limit) with e_v = airspeed_command - airspeed. The integrals stop while their output is
        saturated (no wind-up). A held block at sample_time; outputs read the inputs of the same sample.
        Gains in SI.</description>
      <parameter name="k_theta" default="4"><description>Elevator per pitch attitude error (rad/rad).</description></parameter>
      <parameter name="k_thetai" default="1"><description>Elevator per integrated pitch attitude error (rad/(rad s)).</description></parameter>
      <parameter name="k_q" default="3"><description>Elevator per pitch rate (rad per rad/s, i.e. s).</description></parameter>
      <parameter name="k_h" default="0.0005"><description>Pitch command per altitude error (rad/m).</description></parameter>
      <parameter name="k_hi" default="2e-6"><description>Pitch command per integrated altitude error (rad/(m s)).</description></parameter>
      <parameter name="k_v" default="0.05"><description>Throttle per airspeed error (1/(m/s)).</description></parameter>
      <parameter name="k_vi" default="0.002"><description>Throttle per integrated airspeed error (1/m).</description></parameter>
      <parameter name="pitch_limit" dimension="angle" default="0.0873" min="0"><description>Largest pitch attitude command from trim (5 deg).</description></parameter>
      <parameter name="elevator_limit" dimension="angle" default="0.2618" min="0"><description>Largest elevator command from trim (15 deg).</description></parameter>
      <parameter name="throttle_limit" default="0.3" min="0"><description>Largest throttle command from trim.</description></parameter>
      <parameter name="sample_time" dimension="time" default="0" min="0"><description>Control law period; a multiple of the base step (0: the base step).</description></parameter>
      <input name="altitude" unit="m"><description>Measured altitude.</description></input>
      <input name="altitude_command" unit="m"><description>Altitude to hold.</description></input>
      <input name="theta" unit="rad"><description>Measured pitch attitude from trim.</description></input>
      <input name="q" unit="rad/s"><description>Measured pitch rate.</description></input>
      <input name="airspeed" unit="m/s"><description>Measured true airspeed.</description></input>
      <input name="airspeed_command" unit="m/s"><description>Airspeed to hold.</description></input>
      <output name="elevator" unit="rad" feedthrough="altitude altitude_command theta q"><description>Elevator command from trim.</description></output>
      <output name="throttle" unit="1" feedthrough="airspeed airspeed_command"><description>Throttle command from trim.</description></output>
      <output name="theta_command" unit="rad" feedthrough="altitude altitude_command"><description>The outer loop's pitch attitude command.</description></output>
      <role name="source" types="reference.document"><description>The documents the law comes from.</description></role>
    </type>

    <type name="allocation.twin">
      <description>Control allocation of one axis between a primary and a secondary actuator (the seed
        paper's twin elevator and its Table 4). command is the effective deflection asked for, which the
        aircraft feels as primary + secondary_effectiveness * secondary; select below 0.5 gives control to
        the primary, from 0.5 to the secondary. Transfers are bumpless: the actuator giving up control is
        held at its last command and the other takes the rest. A held block at sample_time.</description>
      <parameter name="secondary_effectiveness" default="1">
        <description>The secondary's authority per radian relative to the primary's (non-zero); link it to the
          aircraft's.</description>
      </parameter>
      <parameter name="secondary_trim" dimension="angle" default="0">
        <description>The secondary's command while the primary has control.</description>
      </parameter>
      <parameter name="sample_time" dimension="time" default="0" min="0"><description>Period; a multiple of the base step (0: the base step).</description></parameter>
      <input name="command" unit="rad"><description>Effective deflection asked for (autopilot and excitation).</description></input>
      <input name="select" unit="1"><description>0: the primary has control; 1: the secondary has it.</description></input>
      <output name="primary" unit="rad" feedthrough="command select"><description>Command of the primary actuator.</description></output>
      <output name="secondary" unit="rad" feedthrough="command select"><description>Command of the secondary actuator.</description></output>
      <output name="active" unit="1" feedthrough="select"><description>0.0 while the primary has control, 1.0 while the secondary has it.</description></output>
    </type>
    <type name="fdd.design.mrfdi">
      <description>The seed paper's MRFDI (fes.fdd.mrfdi): the actuator-feedback variance (reference servo
        model against the feedback instrument) and the parameter variance (sequential least squares of [A B]
        on the commanded inputs against the baseline), combined by Table 3 into the flags actuator fault,
        instrument fault and uncontrolled disturbance; with plugin mrfdi_ftfc also the FTFC's Table 4
        (estimate allocation: 1 moves control to the secondary actuator). Settings in SI.</description>
      <parameter name="plugin" kind="text" default="mrfdi">
        <description>mrfdi (passive) or mrfdi_ftfc (closed loop, with the allocation estimate).</description>
      </parameter>
      <parameter name="isolation" kind="text" choices="inprocess process" default="inprocess"/>
      <parameter name="A" shape="4 4"><description>Baseline state matrix (link it to the aircraft's).</description></parameter>
      <parameter name="B" shape="4 2"><description>Baseline control matrix (link it to the aircraft's).</description></parameter>
      <parameter name="airspeed" dimension="speed"><description>Trim true airspeed U0.</description></parameter>
      <parameter name="servo_time_constant" dimension="time" min="0"><description>Reference model of the elevator servo.</description></parameter>
      <parameter name="engine_time_constant" dimension="time" min="0"><description>Reference model of the engine lag.</description></parameter>
      <parameter name="filter_frequency" dimension="angular_rate" default="1" min="0"><description>Natural frequency of the state-variable filter (rad/s).</description></parameter>
      <parameter name="filter_damping" default="0.7" min="0"><description>Damping ratio of the state-variable filter.</description></parameter>
      <parameter name="memory" dimension="time" default="60" min="0"><description>Memory of the sequential least squares: forgetting factor 1 - Ts / memory.</description></parameter>
      <parameter name="prior_covariance" default="1e4" min="0"><description>Prior covariance of the estimates about the baseline (times the identity).</description></parameter>
      <parameter name="actuator_window" dimension="time" default="2" min="0"><description>Time constant of the actuator-feedback mean square.</description></parameter>
      <parameter name="actuator_threshold" dimension="angle" default="0.005236" min="0"><description>Threshold on the actuator-feedback RMS.</description></parameter>
      <parameter name="parameter_threshold" default="0.25" min="0"><description>Threshold on the parameter variance (share of the derivatives' energy).</description></parameter>
      <parameter name="decision_time" dimension="time" default="20" min="0"><description>Time within which the two channels are combined by Table 3.</description></parameter>
      <parameter name="warmup" dimension="time" default="100" min="0"><description>No decision before this time.</description></parameter>
      <input name="in*"><description>The declared bus signals, in the design's order (wired by the block).</description></input>
      <output name="residuals" shape="n_res" feedthrough="in*"><description>actuator_feedback, actuator_rms, parameter_variance, then the deviations of the 24 parameters from the baseline.</description></output>
      <output name="thresholds" shape="n_res" feedthrough="in*"><description>The thresholds Table 3 holds actuator_rms and parameter_variance against (actuator_threshold, parameter_threshold; NaN for the other residuals), for the report to draw.</description></output>
      <output name="alarms" shape="n_alarm" feedthrough="in*"><description>Actuator fault, instrument fault, uncontrolled disturbance (Table 3), latched.</description></output>
      <output name="estimates" shape="n_est" feedthrough="in*"><description>FTFC only: allocation, 1.0 where control is on the secondary actuator (Table 4).</description></output>
      <output name="failed" feedthrough="in*"/>
      <role name="bus" types="bus" max="1"><description>The bus record listing the signals the design may read.</description></role>
      <role name="source" types="reference.document"><description>The document the design comes from.</description></role>
    </type>
    <type name="identification.state_space">
      <description>An identification case of fes identify: least squares of dx/dt = A x + B u on a simulated
        flight. The regressors are the states and the commanded inputs passed through their actuators' nominal
        first-order lags (input_lags), so that the healthy actuators are part of the model and a faulty one
        shows up as a change of B; the outputs are the state rates. Signals are sampled at the base step in
        float64 from the engine (not from the float32 logs).</description>
      <parameter name="states" kind="text"><description>The state vector, record.port (a vector signal).</description></parameter>
      <parameter name="rates" kind="text"><description>Its time derivative, record.port.</description></parameter>
      <parameter name="inputs" kind="text"><description>The commanded inputs, record.port separated by spaces (scalar signals).</description></parameter>
      <parameter name="input_lags" dimension="time" shape="m" min="0">
        <description>Nominal time constant of each input's actuator (0: the input acts directly).</description>
      </parameter>
      <parameter name="state_names" kind="text" default=""><description>Names of the states, for the output.</description></parameter>
      <parameter name="input_names" kind="text" default=""><description>Names of the inputs, for the output.</description></parameter>
      <role name="scenario" types="scenario"><description>The flight to identify from (its nominal run: no noise).</description></role>
      <role name="aircraft" types="aircraft.*" max="1"><description>The aircraft record whose A and B the estimates are compared with.</description></role>
    </type>
  </catalogue>
</fesdb>
