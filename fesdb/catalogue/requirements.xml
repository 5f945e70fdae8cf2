<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.25-1">
  <description>Record types of the benchmark contract: what a design must achieve on a scenario, scored by the
    figures of merit (fes.fom.requirements reads these parameters from the records a scenario links in the
    role requirement).</description>
  <catalogue>
    <type name="requirement">
      <description>The requirement a scenario's runs are scored against. A detection counts when the first
        alarm after the fault onset t_f comes within the detection window [t_f, t_f + T_req]; an alarm after
        the masking time and before the onset (or anywhere after the masking time in a run without a fault)
        is a false alarm. The window is the smallest of those given: detection_window (a time),
        detection_periods (periods of the fault's oscillation, its frequency drawn per run) and
        detection_angle (the time the surface takes, at the fault's rate or the actuator's rate limit, to
        run that far beyond its command); 0 leaves a kind of window out, and with none a scenario without a
        fault scores false alarms only. The isolation of the fault class is scored for designs that
        isolate.</description>
      <parameter name="detection_window" dimension="time" default="0" min="0">
        <description>T_req as a time (0: none of this kind).</description>
      </parameter>
      <parameter name="detection_periods" dimension="dimensionless" default="0" min="0">
        <description>T_req in periods of the fault's oscillation (Airbus: an oscillatory failure within 3
          periods; 0: none of this kind).</description>
      </parameter>
      <parameter name="detection_angle" dimension="angle" default="0" min="0">
        <description>T_req as the angle the surface may run beyond its command before detection (0: none of
          this kind).</description>
      </parameter>
      <parameter name="false_alarms" dimension="dimensionless" default="0" min="0">
        <description>Runs with a false alarm allowed (ADDSAFE: none).</description>
      </parameter>
      <parameter name="missed_detections" dimension="dimensionless" default="0" min="0">
        <description>Faulty runs without a detection in the window allowed (ADDSAFE: none).</description>
      </parameter>
      <parameter name="masking_time" dimension="time" default="5" min="0">
        <description>Time after the start during which alarms do not count (the trimmed start's transients).
          A record that gives none takes its campaign's masking time (the default here is not used).</description>
      </parameter>
      <parameter name="detection_time" dimension="time" default="0" min="0">
        <description>A bound on the largest detection time over the runs, stricter than the window (0: none).</description>
      </parameter>
      <parameter name="estimation_error" dimension="dimensionless" default="0" min="0">
        <description>A bound on the RMS error of a fault estimate after detection, in the estimate's SI unit
          (0: none).</description>
      </parameter>
      <parameter name="excitation_threshold" dimension="angle" default="0.001745" min="0">
        <description>How far the faulty surface's command must move after the onset for a run to count as
          excited (a jam where the surface already is under a steady command shows nothing); 0.1 deg; 0: any
          movement.</description>
      </parameter>
      <parameter name="disturbance" dimension="dimensionless" default="0" min="0" max="1">
        <description>1: the scenario flies through a disturbance with healthy actuators and sensors (DIST); a
          design's disturbance class raised there, and no fault class, is the correct classification, and
          never a false alarm.</description>
      </parameter>
      <parameter name="tracking_signal" kind="text" default="">
        <description>A logged signal record.port a closed-loop design must keep near its reference after the onset
          (after the masking time in a fault-free run): the altitude a fault-tolerant controller keeps through an
          actuator jam. Empty: no tracking requirement.</description>
      </parameter>
      <parameter name="tracking_reference" kind="text" default="">
        <description>The logged signal record.port it is compared with (the altitude command); empty: its own
          value at the onset.</description>
      </parameter>
      <parameter name="tracking_error" dimension="dimensionless" default="0" min="0">
        <description>A bound on the largest |signal - reference| from the onset to the end, in the signal's SI
          unit (0: none).</description>
      </parameter>
      <role name="source" types="reference.document"><description>Where the figures come from.</description></role>
    </type>
  </catalogue>
</fesdb>
