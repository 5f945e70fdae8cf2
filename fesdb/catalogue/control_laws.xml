<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.15-1">
  <description>Record types of the flight control computer (fes.systems.control_laws): the digital normal law
    that closes the loop from the sensors and the pilot's demands to the actuator commands.</description>
  <catalogue>
    <type name="control_laws">
      <description>The flight control laws of the benchmark aircraft, a held block at the flight control
        computer's rate. Lateral: roll-rate command with bank-angle hold, a yaw damper with washout and turn
        coordination, sideslip feedback, the aileron command allocated antisymmetrically to the four panels
        (li lo ri ro: panel = s_i dA, s = -1 -1 +1 +1). Longitudinal: pitch-rate command with attitude hold
        and an integrator on the attitude error. Auto-thrust: proportional-integral on a complementary
        estimate of the calibrated airspeed (measured airspeed at low frequency, the longitudinal load factor
        at high frequency), both engines alike. Every gain is a table over the measured calibrated airspeed
        (schedule_cas), interpolated linearly and held beyond its ends. The laws start in equilibrium at the
        operating point of the aircraft linked in the role aircraft (integrators preset to the trim
        tailplane and throttle, references to the trim bank, pitch and airspeed), and compute each frame's
        commands from the previous frame's samples (one frame of computation delay). Signs follow RCAM:
        dA positive rolls left, tailplane and rudder as the actuators define them.</description>
      <parameter name="sample_time" dimension="time" default="0.02" min="0">
        <description>FCC period; an integer multiple of the base step (0: the base step).</description>
      </parameter>
      <parameter name="schedule_cas" dimension="speed" shape="n_schedule" min="1">
        <description>Breakpoints of the gain tables: calibrated airspeed, increasing.</description>
      </parameter>
      <parameter name="roll_rate_gain" dimension="time" shape="n_schedule">
        <description>K_p: aileron dA (rad) per rad/s of roll-rate error.</description>
      </parameter>
      <parameter name="bank_gain" dimension="dimensionless" shape="n_schedule">
        <description>K_phi: aileron dA (rad) per rad of bank error.</description>
      </parameter>
      <parameter name="yaw_rate_gain" dimension="time" shape="n_schedule">
        <description>K_r: rudder (rad) per rad/s of washed-out, turn-coordinated yaw rate.</description>
      </parameter>
      <parameter name="sideslip_gain" dimension="dimensionless" shape="n_schedule">
        <description>K_beta: rudder (rad) against each rad of sideslip.</description>
      </parameter>
      <parameter name="pitch_rate_gain" dimension="time" shape="n_schedule">
        <description>K_q: tailplane (rad) per rad/s of pitch-rate error.</description>
      </parameter>
      <parameter name="pitch_gain" dimension="dimensionless" shape="n_schedule">
        <description>K_theta: tailplane (rad) per rad of pitch attitude error.</description>
      </parameter>
      <parameter name="pitch_integral_gain" dimension="per_time" shape="n_schedule">
        <description>K_i: rate of the tailplane integrator (rad/s) per rad of attitude error.</description>
      </parameter>
      <parameter name="speed_gain" dimension="dimensionless" shape="n_schedule">
        <description>K_V: throttle (RCAM throttle units, rad) per m/s of airspeed error, as an SI number
          (s/m is not in the unit vocabulary).</description>
      </parameter>
      <parameter name="speed_integral_gain" dimension="dimensionless" shape="n_schedule">
        <description>K_iV: rate of the throttle integrator (rad/s) per m/s of airspeed error, as an SI number
          (1/m).</description>
      </parameter>
      <parameter name="washout_time_constant" dimension="time" default="1.5" min="0.01">
        <description>Time constant of the yaw damper's washout: a steady yaw rate (a turn) gives no rudder.</description>
      </parameter>
      <parameter name="speed_filter_time_constant" dimension="time" default="40" min="0">
        <description>The auto-thrust holds a complementary estimate of the airspeed: the acceleration along the
          path (g (nx - sin theta)) above 1 / tau, the measured airspeed below; 0: the measured airspeed
          itself. The engines cannot follow the gusts in the measured airspeed; chasing them only moves the
          aircraft.</description>
      </parameter>
      <parameter name="gravity" dimension="acceleration" default="9.81" min="0.01">
        <description>g of the turn coordination's yaw rate (g / V) sin(phi).</description>
      </parameter>
      <parameter name="bank_limit" dimension="angle" default="0.5760" min="0">
        <description>Largest bank reference (33 deg).</description>
      </parameter>
      <parameter name="roll_rate_limit" dimension="angular_rate" default="0.2618" min="0">
        <description>Largest roll-rate demand taken from the pilot (15 deg/s).</description>
      </parameter>
      <parameter name="pitch_rate_limit" dimension="angular_rate" default="0.0873" min="0">
        <description>Largest pitch-rate demand taken from the pilot (5 deg/s).</description>
      </parameter>
      <parameter name="pitch_min" dimension="angle" default="-0.1745">
        <description>Lowest pitch reference (-10 deg).</description>
      </parameter>
      <parameter name="pitch_max" dimension="angle" default="0.3491">
        <description>Highest pitch reference (20 deg).</description>
      </parameter>
      <parameter name="aileron_min" dimension="angle" default="-0.4363"/>
      <parameter name="aileron_max" dimension="angle" default="0.4363">
        <description>Limits of the aileron panel commands (link them to the actuators' stops).</description>
      </parameter>
      <parameter name="elevator_min" dimension="angle" default="-0.4363"/>
      <parameter name="elevator_max" dimension="angle" default="0.1745">
        <description>Limits of the tailplane command and of its integrator (anti-windup).</description>
      </parameter>
      <parameter name="rudder_min" dimension="angle" default="-0.5236"/>
      <parameter name="rudder_max" dimension="angle" default="0.5236"/>
      <parameter name="throttle_min" dimension="angle" default="0.008727"/>
      <parameter name="throttle_max" dimension="angle" default="0.1745">
        <description>Limits of the throttle commands and of the auto-thrust integrator, RCAM throttle units.</description>
      </parameter>
      <input name="p" unit="rad/s"><description>Measured roll rate.</description></input>
      <input name="q" unit="rad/s"><description>Measured pitch rate.</description></input>
      <input name="r" unit="rad/s"><description>Measured yaw rate.</description></input>
      <input name="phi" unit="rad"><description>Measured bank angle.</description></input>
      <input name="theta" unit="rad"><description>Measured pitch attitude.</description></input>
      <input name="beta" unit="rad"><description>Measured sideslip.</description></input>
      <input name="cas" unit="m/s"><description>Measured calibrated airspeed (also the scheduling variable).</description></input>
      <input name="nx" unit="1"><description>Measured longitudinal load factor (g), for the auto-thrust's airspeed estimate.</description></input>
      <input name="roll_demand" unit="rad/s"><description>The pilot's roll-rate demand, right wing down positive.</description></input>
      <input name="pitch_demand" unit="rad/s"><description>The pilot's pitch-rate demand, nose up positive.</description></input>
      <input name="pedal" unit="rad"><description>The pilot's pedal: a rudder demand added to the yaw damper's.</description></input>
      <input name="speed_demand" unit="m/s"><description>Change of the auto-thrust's airspeed target from the trim airspeed.</description></input>
      <output name="ail_li_cmd" unit="rad" feedthrough=""><description>Left inboard aileron panel command.</description></output>
      <output name="ail_lo_cmd" unit="rad" feedthrough=""><description>Left outboard aileron panel command.</description></output>
      <output name="ail_ri_cmd" unit="rad" feedthrough=""><description>Right inboard aileron panel command.</description></output>
      <output name="ail_ro_cmd" unit="rad" feedthrough=""><description>Right outboard aileron panel command.</description></output>
      <output name="elevator_cmd" unit="rad" feedthrough=""><description>Tailplane command.</description></output>
      <output name="rudder_cmd" unit="rad" feedthrough=""><description>Rudder command.</description></output>
      <output name="throttle1_cmd" unit="rad" feedthrough=""><description>Throttle command of engine 1 (RCAM throttle units).</description></output>
      <output name="throttle2_cmd" unit="rad" feedthrough=""><description>Throttle command of engine 2 (RCAM throttle units).</description></output>
      <output name="bank_ref" unit="rad" feedthrough=""><description>The bank angle the laws hold.</description></output>
      <output name="pitch_ref" unit="rad" feedthrough=""><description>The pitch attitude the laws hold.</description></output>
      <output name="speed_ref" unit="m/s" feedthrough=""><description>The calibrated airspeed the auto-thrust holds.</description></output>
      <role name="aircraft" types="aircraft.*" max="1"><description>The aircraft whose operating point the laws start from.</description></role>
      <role name="source" types="reference.document"><description>Where the gains come from.</description></role>
    </type>
  </catalogue>
</fesdb>
