<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.15-1">
  <description>Record types of the pilot and the manoeuvres (fes.systems.pilot). A manoeuvre is a record
    that a scenario lists as a member and that attaches to the pilot by its target link, so its parameters
    may be uncertain (drawn per run) and a scenario picks its manoeuvres by listing them. Signs: roll right
    wing down positive, pitch nose up positive, pedal as the rudder (trailing edge left, nose left
    positive), airspeed faster positive. A manoeuvre switches at the first base step at or after its
    switching time.</description>
  <catalogue>
    <type name="pilot">
      <description>The pilot: the sum of the demands of the attached manoeuvres, as side stick (roll and
        pitch rate demands), pedals (rudder demand) and the auto-thrust's speed selector. Turns and
        bank-to-bank rolls are flown on the measured bank angle: roll demand = bank_gain x (target bank -
        bank), limited to roll_rate, and wings level for settle_time after the manoeuvre's last segment,
        after which the stick is let go (the laws hold the bank). A held block.</description>
      <parameter name="sample_time" dimension="time" default="0" min="0">
        <description>Step of the pilot; a multiple of the base step (0: the base step).</description>
      </parameter>
      <parameter name="bank_gain" dimension="per_time" default="0.8" min="0.001">
        <description>Roll-rate demand per rad of bank error when flying to a bank angle.</description>
      </parameter>
      <parameter name="roll_rate" dimension="angular_rate" default="0.1745" min="0">
        <description>Largest roll-rate demand when flying to a bank angle (10 deg/s).</description>
      </parameter>
      <input name="phi" unit="rad"><description>Measured bank angle (the attitude indicator).</description></input>
      <output name="roll_demand" unit="rad/s" feedthrough="phi"><description>Roll-rate demand.</description></output>
      <output name="pitch_demand" unit="rad/s" feedthrough=""><description>Pitch-rate demand.</description></output>
      <output name="pedal" unit="rad" feedthrough=""><description>Rudder demand.</description></output>
      <output name="speed_demand" unit="m/s" feedthrough=""><description>Change of the airspeed target.</description></output>
    </type>

    <type name="manoeuvre.stick_step">
      <description>A side-stick step: a constant roll or pitch rate demand from start for duration (0: to the
        end of the run).</description>
      <parameter name="axis" kind="text" choices="roll pitch" default="roll"/>
      <parameter name="amplitude" dimension="angular_rate"><description>Rate demand during the step.</description></parameter>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="duration" dimension="time" default="0" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"><description>0: the manoeuvre is not flown (per run).</description></parameter>
      <role name="target" types="pilot" max="1"><description>The pilot that flies it.</description></role>
    </type>
    <type name="manoeuvre.stick_doublet">
      <description>A side-stick doublet: +amplitude for width, then -amplitude for width.</description>
      <parameter name="axis" kind="text" choices="roll pitch" default="roll"/>
      <parameter name="amplitude" dimension="angular_rate"/>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="width" dimension="time" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
    <type name="manoeuvre.pedal_step">
      <description>A pedal step: a rudder demand from start for duration (0: to the end of the run).</description>
      <parameter name="amplitude" dimension="angle"/>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="duration" dimension="time" default="0" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
    <type name="manoeuvre.pedal_doublet">
      <description>A pedal doublet: +amplitude for width, then -amplitude for width.</description>
      <parameter name="amplitude" dimension="angle"/>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="width" dimension="time" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
    <type name="manoeuvre.speed_step">
      <description>A step of the auto-thrust's airspeed target from start for duration (0: to the end).</description>
      <parameter name="amplitude" dimension="speed"/>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="duration" dimension="time" default="0" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
    <type name="manoeuvre.turn">
      <description>A turn: roll to bank at start, hold it for duration, roll out wings level.</description>
      <parameter name="bank" dimension="angle"><description>Bank of the turn (positive: a right turn).</description></parameter>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="duration" dimension="time" min="0"/>
      <parameter name="settle_time" dimension="time" default="8" min="0">
        <description>Wings-level flying after the roll-out before the stick is let go.</description>
      </parameter>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
    <type name="manoeuvre.bank_to_bank">
      <description>Bank-to-bank rolls: to +bank at start, to -bank after hold, and so on for reversals rolls
        after the first, then wings level.</description>
      <parameter name="bank" dimension="angle"/>
      <parameter name="start" dimension="time" min="0"/>
      <parameter name="hold" dimension="time" min="0.01"><description>Time at each bank.</description></parameter>
      <parameter name="reversals" default="1" min="0" max="100"><description>Rolls from one side to the other.</description></parameter>
      <parameter name="settle_time" dimension="time" default="8" min="0"/>
      <parameter name="enable" default="1" min="0" max="1"/>
      <role name="target" types="pilot" max="1"/>
    </type>
  </catalogue>
</fesdb>
