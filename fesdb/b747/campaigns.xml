<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.25-1">
  <description>Campaigns of the B747 case: MRFDI with one threshold set over the seed paper's four
    situations (fault-free, actuator fault, instrument fault, uncontrolled disturbance), and the FTFC on the
    same situations.</description>
  <table name="b747_campaigns">
    <record id="b747_mrfdi_assessment" type="campaign">
      <description>MRFDI over 50 draws of each situation: its Table 3 flags make a confusion matrix (the
        first flag raised in each run against the situation).</description>
      <parameter name="samples" value="50"/>
      <parameter name="seed" value="747"/>
      <parameter name="chunk_size" value="50"/>
      <parameter name="masking_time" value="100" unit="s"/>
      <parameter name="log" value="b747.altitude b747_altitude_command.y act_b747_elevator.surface sen_b747_elevator.measured b747_allocation.primary"/>
      <parameter name="decimation" value="25"/>
      <parameter name="purpose" value="assessment"/>
      <link role="scenario" to="b747_fault_free"/>
      <link role="scenario" to="b747_actuator_fault"/>
      <link role="scenario" to="b747_instrument_fault"/>
      <link role="scenario" to="b747_disturbance"/>
      <link role="design" to="b747_mrfdi"/>
    </record>
    <record id="b747_ftfc_assessment" type="campaign">
      <description>The FTFC in the loop over 20 draws of each situation: MRFDI's decision moves the elevator's
        control to the secondary actuator, and the altitude it keeps is scored (req_b747_ftfc).</description>
      <parameter name="samples" value="20"/>
      <parameter name="seed" value="747"/>
      <parameter name="chunk_size" value="21"/>
      <parameter name="masking_time" value="100" unit="s"/>
      <parameter name="log" value="b747.altitude b747_altitude_command.y act_b747_elevator.surface sen_b747_elevator.measured b747_allocation.primary b747_allocation.active"/>
      <parameter name="decimation" value="25"/>
      <parameter name="purpose" value="assessment"/>
      <link role="scenario" to="b747_ftfc_fault_free"/>
      <link role="scenario" to="b747_ftfc_actuator_fault"/>
      <link role="scenario" to="b747_ftfc_instrument_fault"/>
      <link role="scenario" to="b747_ftfc_disturbance"/>
      <link role="design" to="b747_ftfc"/>
    </record>
  </table>
</fesdb>
