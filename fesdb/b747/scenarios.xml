<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.25-1">
  <description>The seed paper's scenarios on the B747 under altitude hold: an altitude step (its Figure 2),
    the identification flight, and the fault-free flight, actuator fault, instrument fault and uncontrolled
    disturbance, without and with the fault-tolerant controller (FTFC).</description>
  <table name="b747_scenarios">
    <record id="b747_altitude_step" type="scenario">
      <description>Altitude hold holding a commanded climb of 100 m at 10 s, no excitation (the seed paper's
        Figure 2).</description>
      <parameter name="base_step" value="0.02" unit="s"/>
      <parameter name="duration" value="200" unit="s"/>
      <parameter name="log" value="b747.altitude b747_altitude_climb.y b747.u b747.alpha b747.theta b747_elevator_command.y b747_throttle_command.y"/>
      <link role="member" to="b747_closed_loop"/>
      <link role="member" to="b747_altitude_climb"/>
      <link role="member" to="b747_no_excitation"/>
      <link port="b747_autopilot.altitude_command" to="b747_altitude_climb.y"/>
      <link port="b747_elevator_command.in2" to="b747_no_excitation.y"/>
      <link port="b747_throttle_command.in2" to="b747_no_excitation.y"/>
      <link role="source" to="jaganraj_velu_2019"/>
    </record>
    <record id="b747_fault_free" type="scenario">
      <description>Fault-free cruise under altitude hold with the excitation.</description>
      <parameter name="base_step" value="0.02" unit="s"/>
      <parameter name="duration" value="420" unit="s"/>
      <parameter name="log" value="b747.altitude b747_altitude_command.y b747.u b747.alpha b747.theta b747_elevator_command.y b747_throttle_command.y b747_allocation.primary act_b747_elevator.surface sen_b747_elevator.measured act_b747_elevator_secondary.position b747_allocation.active"/>
      <parameter name="decimation" value="5"/>
      <link role="member" to="b747_closed_loop"/>
      <link role="source" to="jaganraj_velu_2019"/>
    </record>
    <record id="b747_identification" type="scenario">
      <description>The identification flight of fes identify: the fault-free cruise, 60 s.</description>
      <parameter name="duration" value="60" unit="s"/>
      <link role="extends" to="b747_fault_free"/>
    </record>
    <record id="b747_actuator_fault" type="scenario">
      <description>The primary elevator jams off its trim at about 350 s.</description>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="f_b747_elevator_jam"/>
    </record>
    <record id="b747_instrument_fault" type="scenario">
      <description>The primary elevator's feedback instrument fails (a bias) at about 350 s.</description>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="f_b747_elevator_instrument"/>
    </record>
    <record id="b747_disturbance" type="scenario">
      <description>A gust along the airspeed at about 350 s, actuators and sensors healthy.</description>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="b747_gust"/>
      <link port="b747.gust_u" to="b747_gust.y"/>
      <link role="requirement" to="req_disturbance"/>
    </record>
    <record id="b747_ftfc_fault_free" type="scenario">
      <description>The fault-free cruise with the FTFC in the loop: MRFDI's decision drives the allocation.</description>
      <parameter name="log" value="b747.altitude b747_altitude_command.y b747_elevator_command.y b747_allocation.primary b747_allocation.secondary act_b747_elevator.surface sen_b747_elevator.measured act_b747_elevator_secondary.position b747_allocation.active b747_ftfc_flags.y1 b747_ftfc_flags.y2 b747_ftfc_flags.y3 b747_ftfc_channels.y1 b747_ftfc_channels.y2 b747_ftfc_channels.y3 b747_ftfc_channels.y22 b747_ftfc_channels.y24"/>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="b747_ftfc_loop"/>
      <link port="b747_allocation.select" to="b747_ftfc_select.y1"/>
      <link role="requirement" to="req_b747_ftfc"/>
    </record>
    <record id="b747_ftfc_actuator_fault" type="scenario">
      <description>The primary elevator jams with the FTFC in the loop: control moves to the secondary.</description>
      <parameter name="log" value="b747.altitude b747_altitude_command.y b747_elevator_command.y b747_allocation.primary b747_allocation.secondary act_b747_elevator.surface sen_b747_elevator.measured act_b747_elevator_secondary.position b747_allocation.active b747_ftfc_flags.y1 b747_ftfc_flags.y2 b747_ftfc_flags.y3 b747_ftfc_channels.y1 b747_ftfc_channels.y2 b747_ftfc_channels.y3 b747_ftfc_channels.y22 b747_ftfc_channels.y24"/>
      <link role="extends" to="b747_actuator_fault"/>
      <link role="member" to="b747_ftfc_loop"/>
      <link port="b747_allocation.select" to="b747_ftfc_select.y1"/>
      <link role="requirement" to="req_b747_ftfc"/>
    </record>
    <record id="b747_ftfc_instrument_fault" type="scenario">
      <description>The feedback instrument fails with the FTFC in the loop: the primary keeps control.</description>
      <parameter name="log" value="b747.altitude b747_altitude_command.y b747_elevator_command.y b747_allocation.primary b747_allocation.secondary act_b747_elevator.surface sen_b747_elevator.measured act_b747_elevator_secondary.position b747_allocation.active b747_ftfc_flags.y1 b747_ftfc_flags.y2 b747_ftfc_flags.y3 b747_ftfc_channels.y1 b747_ftfc_channels.y2 b747_ftfc_channels.y3 b747_ftfc_channels.y22 b747_ftfc_channels.y24"/>
      <link role="extends" to="b747_instrument_fault"/>
      <link role="member" to="b747_ftfc_loop"/>
      <link port="b747_allocation.select" to="b747_ftfc_select.y1"/>
      <link role="requirement" to="req_b747_ftfc"/>
    </record>
    <record id="b747_ftfc_disturbance" type="scenario">
      <description>A gust with the FTFC in the loop: the primary keeps control.</description>
      <parameter name="log" value="b747.altitude b747_altitude_command.y b747_elevator_command.y b747_allocation.primary b747_allocation.secondary act_b747_elevator.surface sen_b747_elevator.measured act_b747_elevator_secondary.position b747_allocation.active b747_ftfc_flags.y1 b747_ftfc_flags.y2 b747_ftfc_flags.y3 b747_ftfc_channels.y1 b747_ftfc_channels.y2 b747_ftfc_channels.y3 b747_ftfc_channels.y22 b747_ftfc_channels.y24 b747_gust.y"/>
      <link role="extends" to="b747_disturbance"/>
      <link role="member" to="b747_ftfc_loop"/>
      <link port="b747_allocation.select" to="b747_ftfc_select.y1"/>
      <link role="requirement" to="req_b747_ftfc_disturbance"/>
    </record>
  </table>
  <table name="b747_requirements">
    <record id="req_b747_ftfc" type="requirement">
      <description>The FTFC in the loop keeps the altitude hold: the altitude within 50 m of its command from the
        onset to the end (after the masking time in the fault-free flight; this project's bound), the fault
        detected before the end of the run.</description>
      <parameter name="tracking_signal" value="b747.altitude"/>
      <parameter name="tracking_reference" value="b747_altitude_command.y"/>
      <parameter name="tracking_error" value="50"/>
    </record>
    <record id="req_b747_ftfc_disturbance" type="requirement">
      <description>The gust with the FTFC in the loop: no fault alarm (the MRFDI's disturbance flag is the right
        diagnosis), the altitude kept within 50 m of its command as in req_b747_ftfc.</description>
      <parameter name="false_alarms" value="0"/>
      <parameter name="disturbance" value="1"/>
      <parameter name="tracking_signal" value="b747.altitude"/>
      <parameter name="tracking_reference" value="b747_altitude_command.y"/>
      <parameter name="tracking_error" value="50"/>
    </record>
  </table>
  <table name="b747_identification_cases">
    <record id="b747_identify" type="identification.state_space">
      <description>fes identify b747: [A B] of the rigid body from the noise-free identification flight, the
        elevator and throttle commands through the nominal servo (0.1 s) and engine (3.5 s) lags.</description>
      <parameter name="states" value="b747.state"/>
      <parameter name="rates" value="b747.state_rate"/>
      <parameter name="inputs" value="b747_elevator_command.y b747_throttle_command.y"/>
      <parameter name="input_lags" expr="[act_b747_elevator.time_constant, b747_engine.tau]" unit="s"/>
      <parameter name="state_names" value="u w q theta"/>
      <parameter name="input_names" value="elevator throttle"/>
      <link role="scenario" to="b747_identification"/>
      <link role="aircraft" to="b747"/>
    </record>
  </table>
  <table name="b747_altitude">
    <record id="b747_altitude_climb" type="source.step">
      <description>A climb of 100 m from the trim altitude, commanded at 10 s.</description>
      <parameter name="step_time" value="10" unit="s"/>
      <parameter name="initial" expr="b747.altitude"/>
      <parameter name="final" expr="b747.altitude + 100"/>
    </record>
  </table>
</fesdb>
