<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.15-1">
  <description>Record types of the reference FDD designs (fes.fdd.reference) and of the pseudo-linear
    assessment (fes.aircraft.lti_grid). A design record of these types runs in the fdd.design block, which
    checks every setting against the design's declarations; the defaults here are the designs' own (SI).</description>
  <catalogue>
    <type name="fdd.design.local_monitor">
      <description>The industrial local monitor (fes.fdd.reference.local_monitor): per actuator (ail li lo ri ro, elevator, rudder) the nominal servo model's response to the command against the rod sensor, alarm fault.ACTUATOR when |rod sensor - model| exceeds threshold + threshold_gain x (peak envelope of the command rate) for confirmation_time. Settings in SI, one value per actuator in that order.</description>
      <parameter name="plugin" kind="text" default="local_monitor"/>
      <parameter name="isolation" kind="text" choices="inprocess process" default="inprocess"/>
      <parameter name="threshold" dimension="angle" shape="6" default="0.00872664626 0.00872664626 0.00872664626 0.00872664626 0.00872664626 0.00872664626"><description>Alarm threshold on |rod sensor - model| with the command still.</description></parameter>
      <parameter name="threshold_gain" dimension="time" shape="6" default="0.05 0.05 0.05 0.05 0.05 0.05"><description>Threshold increase per unit of command-rate envelope.</description></parameter>
      <parameter name="activity_decay" dimension="time" default="0.5"><description>Decay time constant of the command-rate envelope.</description></parameter>
      <parameter name="confirmation_time" dimension="time" default="0.05"><description>Time the residual must stay over the threshold.</description></parameter>
      <parameter name="time_constant" dimension="time" shape="6" default="0.15 0.15 0.15 0.15 0.15 0.3"><description>Nominal servo time constants.</description></parameter>
      <parameter name="rate_limit" dimension="angular_rate" shape="6" default="0.436332313 0.436332313 0.436332313 0.436332313 0.2617993878 0.436332313"><description>Nominal servo rate limits.</description></parameter>
      <parameter name="position_min" dimension="angle" shape="6" default="-0.436332313 -0.436332313 -0.436332313 -0.436332313 -0.436332313 -0.5235987756"><description>Nominal lower stops.</description></parameter>
      <parameter name="position_max" dimension="angle" shape="6" default="0.436332313 0.436332313 0.436332313 0.436332313 0.1745329252 0.5235987756"><description>Nominal upper stops.</description></parameter>
      <parameter name="delay" dimension="time" shape="6" default="0.075 0.075 0.075 0.075 0.075 0.075"><description>Nominal command delays.</description></parameter>
      <input name="in*"><description>The declared bus signals, in the design's order (wired by the block).</description></input>
      <output name="residuals" shape="n_res" feedthrough="in*"><description>Act_ail_li_tracking, act_ail_lo_tracking, act_ail_ri_tracking, act_ail_ro_tracking, act_elev_tracking, act_rud_tracking.</description></output>
      <output name="alarms" shape="n_alarm" feedthrough="in*"><description>Fault.act_ail_li, fault.act_ail_lo, fault.act_ail_ri, fault.act_ail_ro, fault.act_elev, fault.act_rud.</description></output>
      <output name="thresholds" shape="n_res" feedthrough="in*"><description>The threshold applied to each residual: threshold + threshold_gain x a (rad).</description></output>
      <output name="failed" feedthrough="in*"/>
      <role name="bus" types="bus" max="1"><description>The bus record listing the signals the design may read.</description></role>
    </type>
    <type name="fdd.design.hinf_global">
      <description>The global H-infinity model-matching filter of the left inboard aileron (fes.fdd.reference.hinf; the seed paper's design): the lateral measurements and the nominal servo models of the five lateral commands into the linear filter of fesdb/designs/hinf_global.npz (tools/synthesise_hinf.py), alarm fault.act_ail_li when |f| exceeds threshold + manoeuvre_gain x m + turbulence_gain x w for confirmation_time, m the peak envelope of the aileron commands' deviation from their trim, w the RMS of the band-passed lateral load factor above its still-air level. Servo figures in the order rudder, ail li, ri, lo, ro.</description>
      <parameter name="plugin" kind="text" default="hinf_global"/>
      <parameter name="isolation" kind="text" choices="inprocess process" default="inprocess"/>
      <parameter name="threshold" dimension="angle" shape="1" default="0.005235987756"><description>Alarm threshold on |f| in still air with the commands at trim.</description></parameter>
      <parameter name="manoeuvre_gain" shape="1" default="0.4"><description>Threshold increase per unit of aileron deflection envelope.</description></parameter>
      <parameter name="turbulence_gain" dimension="angle" shape="1" default="87.2664626"><description>Threshold increase per g of turbulence level.</description></parameter>
      <parameter name="confirmation_time" dimension="time" default="0.5"><description>Time |f| must stay over the threshold.</description></parameter>
      <parameter name="manoeuvre_decay" dimension="time" default="2"><description>Decay time constant of the aileron deflection envelope.</description></parameter>
      <parameter name="turbulence_band" dimension="time" shape="2" default="0.1 0.03"><description>High-pass and low-pass time constants of the lateral load factor's band.</description></parameter>
      <parameter name="turbulence_level_time" dimension="time" shape="2" default="1 20"><description>Rise and fall time constants of its mean square.</description></parameter>
      <parameter name="turbulence_floor" default="0.0007"><description>Its RMS in still air with the transport-grade accelerometer (0.001 g noise), subtracted (g).</description></parameter>
      <parameter name="time_constant" dimension="time" shape="5" default="0.3 0.15 0.15 0.15 0.15"><description>Nominal servo time constants (rud li ri lo ro).</description></parameter>
      <parameter name="rate_limit" dimension="angular_rate" shape="5" default="0.436332313 0.436332313 0.436332313 0.436332313 0.436332313"><description>Nominal servo rate limits.</description></parameter>
      <parameter name="position_min" dimension="angle" shape="5" default="-0.5235987756 -0.436332313 -0.436332313 -0.436332313 -0.436332313"><description>Nominal lower stops.</description></parameter>
      <parameter name="position_max" dimension="angle" shape="5" default="0.5235987756 0.436332313 0.436332313 0.436332313 0.436332313"><description>Nominal upper stops.</description></parameter>
      <parameter name="delay" dimension="time" shape="5" default="0.075 0.075 0.075 0.075 0.075"><description>Nominal command delays.</description></parameter>
      <input name="in*"><description>The declared bus signals, in the design's order (wired by the block).</description></input>
      <output name="residuals" shape="n_res" feedthrough="in*"><description>F_ail_li.</description></output>
      <output name="alarms" shape="n_alarm" feedthrough="in*"><description>Fault.act_ail_li.</description></output>
      <output name="thresholds" shape="n_res" feedthrough="in*"><description>The threshold applied to f: threshold + manoeuvre_gain x m + turbulence_gain x w (rad).</description></output>
      <output name="failed" feedthrough="in*"/>
      <role name="bus" types="bus" max="1"><description>The bus record listing the signals the design may read.</description></role>
    </type>
    <type name="fdd.design.kalman_cusum">
      <description>Observer residual (fes.fdd.reference.kalman): a steady-state Kalman filter on the lateral design model of fesdb/designs/lateral_model.npz, augmented with first-order turbulence and a random-walk fault of the left inboard aileron; its fault estimate divided by noise_floor + manoeuvre_gain x m + turbulence_gain x w (the activity of the global H-infinity filter's threshold) goes into a two-sided CUSUM (drift, threshold). Servo figures in the order rudder, ail li, ri, lo, ro.</description>
      <parameter name="plugin" kind="text" default="kalman_cusum"/>
      <parameter name="isolation" kind="text" choices="inprocess process" default="inprocess"/>
      <parameter name="noise_floor" dimension="angle" default="0.00872664626"><description>Expected spread of the estimate in still air with the commands at trim.</description></parameter>
      <parameter name="manoeuvre_gain" default="0.4"><description>Its increase per unit of aileron deflection envelope.</description></parameter>
      <parameter name="turbulence_gain" dimension="angle" default="87.2664626"><description>Its increase per g of turbulence level.</description></parameter>
      <parameter name="drift" default="0.5"><description>CUSUM drift on the normalised estimate.</description></parameter>
      <parameter name="threshold" default="5"><description>CUSUM decision threshold (normalised estimate x samples).</description></parameter>
      <parameter name="turbulence" shape="3" default="0.84 0.013 0.008"><description>Turbulence standard deviations: gust_v m/s, gust_p gust_r rad/s (light turbulence at the design point).</description></parameter>
      <parameter name="turbulence_time" dimension="time" shape="3" default="3.8 0.71 0.53"><description>Turbulence correlation times (L/V, 4b/(pi V), 3b/(pi V)).</description></parameter>
      <parameter name="fault_rate" dimension="angle" default="0.01745329252"><description>Fault random walk: its standard deviation after 1 s.</description></parameter>
      <parameter name="sensor_noise" shape="5" default="0.001745329252 0.000872664626 0.000872664626 0.0001745329252 0.001"><description>Sensor noise, SI: beta rad, p r rad/s, phi rad, ny g.</description></parameter>
      <parameter name="servo_noise" dimension="angle" default="0.005235987756"><description>Error of the servo models per surface.</description></parameter>
      <parameter name="time_constant" dimension="time" shape="5" default="0.3 0.15 0.15 0.15 0.15"><description>Nominal servo time constants (rud li ri lo ro).</description></parameter>
      <parameter name="rate_limit" dimension="angular_rate" shape="5" default="0.436332313 0.436332313 0.436332313 0.436332313 0.436332313"><description>Nominal servo rate limits.</description></parameter>
      <parameter name="position_min" dimension="angle" shape="5" default="-0.5235987756 -0.436332313 -0.436332313 -0.436332313 -0.436332313"><description>Nominal lower stops.</description></parameter>
      <parameter name="position_max" dimension="angle" shape="5" default="0.5235987756 0.436332313 0.436332313 0.436332313 0.436332313"><description>Nominal upper stops.</description></parameter>
      <parameter name="delay" dimension="time" shape="5" default="0.075 0.075 0.075 0.075 0.075"><description>Nominal command delays.</description></parameter>
      <parameter name="manoeuvre_decay" dimension="time" default="2"><description>Decay time constant of the aileron deflection envelope.</description></parameter>
      <parameter name="turbulence_band" dimension="time" shape="2" default="0.1 0.03"><description>High-pass and low-pass time constants of the lateral load factor's band.</description></parameter>
      <parameter name="turbulence_level_time" dimension="time" shape="2" default="1 20"><description>Rise and fall time constants of its mean square.</description></parameter>
      <parameter name="turbulence_floor" default="0.0007"><description>Its RMS in still air with the transport-grade accelerometer (0.001 g noise), subtracted (g).</description></parameter>
      <input name="in*"><description>The declared bus signals, in the design's order (wired by the block).</description></input>
      <output name="residuals" shape="n_res" feedthrough="in*"><description>F_ail_li, cusum.</description></output>
      <output name="alarms" shape="n_alarm" feedthrough="in*"><description>Fault.act_ail_li.</description></output>
      <output name="thresholds" shape="n_res" feedthrough="in*"><description>The threshold applied to each residual: none to f (NaN), threshold to the CUSUM statistic.</description></output>
      <output name="failed" feedthrough="in*"/>
      <role name="bus" types="bus" max="1"><description>The bus record listing the signals the design may read.</description></role>
    </type>
    <type name="aircraft.lti_grid">
      <description>The flight-envelope grid's linear plants as an aircraft (fes.aircraft.lti_grid), for the
        pseudo-linear assessment: each run simulates the plant its index picks, dx/dt = A dx + B (u - u0),
        y = y0 + C dx + D (u - u0), in still air, with RCAM's input and output names (outputs absolute: trim
        plus deviation). The plants are those of the grid record linked in the role grid (trimmed and linearised
        once per process), or of a fes plants file.</description>
      <parameter name="plant" default="0" min="0"><description>Index of the run's plant in the grid's list of
        trimmed points (rounded to the nearest integer); give it an uncertainty and a grid axis to sweep
        every plant.</description></parameter>
      <parameter name="file" kind="text" default=""><description>A plants file of fes plants (HDF5), relative to
        the folder of the file that holds the record; empty: the grid record of the role grid.</description></parameter>
      <input name="ail_li" unit="rad"/>
      <input name="ail_lo" unit="rad"/>
      <input name="ail_ri" unit="rad"/>
      <input name="ail_ro" unit="rad"/>
      <input name="elevator" unit="rad"/>
      <input name="rudder" unit="rad"/>
      <input name="throttle1" unit="rad"/>
      <input name="throttle2" unit="rad"/>
      <output name="u" unit="m/s" feedthrough=""/>
      <output name="v" unit="m/s" feedthrough=""/>
      <output name="w" unit="m/s" feedthrough=""/>
      <output name="p" unit="rad/s" feedthrough=""/>
      <output name="q" unit="rad/s" feedthrough=""/>
      <output name="r" unit="rad/s" feedthrough=""/>
      <output name="phi" unit="rad" feedthrough=""/>
      <output name="theta" unit="rad" feedthrough=""/>
      <output name="psi" unit="rad" feedthrough=""/>
      <output name="north" unit="m" feedthrough=""/>
      <output name="east" unit="m" feedthrough=""/>
      <output name="altitude" unit="m" feedthrough=""/>
      <output name="eng1" unit="rad" feedthrough=""/>
      <output name="eng2" unit="rad" feedthrough=""/>
      <output name="state" shape="14" unit="1" feedthrough=""><description>Trim state plus deviation, in the order above.</description></output>
      <output name="alpha" unit="rad" feedthrough=""/>
      <output name="beta" unit="rad" feedthrough=""/>
      <output name="tas" unit="m/s" feedthrough=""/>
      <output name="cas" unit="m/s" feedthrough=""/>
      <output name="mach" unit="1" feedthrough=""/>
      <output name="nx" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder"/>
      <output name="ny" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder"/>
      <output name="nz" unit="1" feedthrough="ail_li ail_lo ail_ri ail_ro elevator rudder"/>
      <output name="gamma" unit="rad" feedthrough=""/>
      <output name="track" unit="rad" feedthrough=""/>
      <output name="ground_speed" unit="m/s" feedthrough=""/>
      <role name="grid" types="analysis.envelope_grid" max="1"><description>The envelope grid whose plants the block runs.</description></role>
      <role name="aircraft" types="aircraft.*" max="1"><description>The aircraft the plants linearise.</description></role>
    </type>
    <type name="initial.lti_grid">
      <description>Every run starts at the trim of its own plant of an aircraft.lti_grid block: the block's
        controls and outputs (the actuators and sensors start there), and the same values under the id of the
        aircraft the plants linearise, where the control laws look for the aircraft's trim.</description>
      <role name="plants" types="aircraft.lti_grid" max="1"><description>The scenario's aircraft.lti_grid block.</description></role>
    </type>
  </catalogue>
</fesdb>
