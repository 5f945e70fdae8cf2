<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.15-1">
  <description>The assessment set: the campaigns that score designs (ADDSAFE's benchmarking-and-validation edition), with seeds of their own, so their draws of the fault parameters, onsets, aircraft, manoeuvre times and turbulence are none that a tuning campaign saw. The default, assessment (which fes benchmark runs as the campaign benchmark of fesdb/designs.xml, assessment with the reference designs), is every benchmark scenario with 60 Latin-hypercube draws and its nominal run, sized to run with the reference designs in a few minutes on 2 cores (one chunk per scenario: a batch of runs costs little more than one; bench/scenarios.py estimates the simulation at about a minute on 2 workers).</description>
  <table name="campaigns">
    <record id="assessment" type="campaign">
      <description>The default assessment: every benchmark scenario, 60 Latin-hypercube draws of its uncertainties and the nominal run.</description>
      <parameter name="purpose" value="assessment"/>
      <parameter name="samples" value="60"/>
      <parameter name="sampling" value="lhs"/>
      <parameter name="seed" value="20261215"/>
      <parameter name="chunk_size" value="64"/>
      <parameter name="nominal" value="1"/>
      <parameter name="masking_time" value="5" unit="s"/>
      <parameter name="log" value="fcl.*_cmd act_*.surface rcam.phi rcam.beta rcam.p rcam.r rcam.q rcam.alpha rcam.tas"/>
      <parameter name="decimation" value="5"/>
      <link role="scenario" to="sc_fault_free"/>
      <link role="scenario" to="sc_lateral_fault_free_calm"/>
      <link role="scenario" to="sc_ail_li_liquid_jam"/>
      <link role="scenario" to="sc_ail_li_solid_jam"/>
      <link role="scenario" to="sc_ail_li_jam_in_place"/>
      <link role="scenario" to="sc_ail_li_disconnection"/>
      <link role="scenario" to="sc_ail_li_solid_jam_turbulence"/>
      <link role="scenario" to="sc_ail_li_disconnection_turbulence"/>
      <link role="scenario" to="sc_ail_lo_ofc_liquid"/>
      <link role="scenario" to="sc_elev_ofc_solid"/>
      <link role="scenario" to="sc_ail_ro_runaway"/>
      <link role="scenario" to="sc_alpha_bias"/>
      <link role="scenario" to="sc_gust_lateral"/>
    </record>
    <record id="assessment_extended" type="campaign">
      <description>A larger assessment for the final scores: 250 Latin-hypercube draws per scenario, and ten minutes of hands-off flight in moderate turbulence (the exposure of false alarms per flight hour).</description>
      <parameter name="purpose" value="assessment"/>
      <parameter name="samples" value="250"/>
      <parameter name="sampling" value="lhs"/>
      <parameter name="seed" value="20261216"/>
      <parameter name="chunk_size" value="250"/>
      <parameter name="nominal" value="1"/>
      <parameter name="masking_time" value="5" unit="s"/>
      <parameter name="log" value="fcl.*_cmd act_*.surface rcam.phi rcam.beta rcam.p rcam.r rcam.q rcam.alpha rcam.tas"/>
      <parameter name="decimation" value="10"/>
      <link role="scenario" to="sc_fault_free"/>
      <link role="scenario" to="sc_lateral_fault_free_calm"/>
      <link role="scenario" to="sc_ail_li_liquid_jam"/>
      <link role="scenario" to="sc_ail_li_solid_jam"/>
      <link role="scenario" to="sc_ail_li_jam_in_place"/>
      <link role="scenario" to="sc_ail_li_disconnection"/>
      <link role="scenario" to="sc_ail_li_solid_jam_turbulence"/>
      <link role="scenario" to="sc_ail_li_disconnection_turbulence"/>
      <link role="scenario" to="sc_ail_lo_ofc_liquid"/>
      <link role="scenario" to="sc_elev_ofc_solid"/>
      <link role="scenario" to="sc_ail_ro_runaway"/>
      <link role="scenario" to="sc_alpha_bias"/>
      <link role="scenario" to="sc_gust_lateral"/>
      <link role="scenario" to="sc_cruise_turbulence"/>
    </record>
  </table>
</fesdb>
