<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>Record types of the FDD designs (fes.fdd): a design written in Python (fdd.design) and a
    linear filter read from a file (fdd.statespace). Both run as held blocks at the design's sample time,
    read the bus signals they declare from the bus record they link in the role "bus", and output
    residuals, alarms (0 or 1, one per alarm class) and, where the design has them, fault estimates.
    Guide: docs/designs.md.</description>
  <catalogue>
    <description>FDD designs under test. A design's own tuning parameters (settings) are declared by a
      type of its own, fdd.design.NAME, which repeats plugin, isolation and the bus role and adds the
      settings with their dimensions; records of that type run in the same block as fdd.design, which
      checks every setting against those the design declares.</description>

    <type name="fdd.design">
      <description>A design given by its Python class, at the defaults of its settings. The block's inputs
        in1 .. inN are the bus signals the design declares, in its order; it wires them itself. A design
        reading a signal that is not on the bus, or that the bus marks unreadable, is refused at
        assembly.</description>
      <parameter name="plugin" kind="text">
        <description>The design: a registered name (fes designs list), module:Class, or
          path/to/file.py:Class (relative to the folder of the file that holds the record).</description>
      </parameter>
      <parameter name="isolation" kind="text" choices="inprocess process" default="inprocess">
        <description>process: run the design in a worker process of its own (untrusted code); its
          failure, crash or hang fails only its own runs.</description>
      </parameter>
      <input name="in*">
        <description>The declared bus signals, in the design's order (wired by the block).</description>
      </input>
      <output name="residuals" shape="n_res" feedthrough="in*">
        <description>The design's residuals, in its order, in their SI units; NaN in a run the design
          failed. Without direct feedthrough (a closed-loop design) no output reads the inputs of the same
          sample.</description>
      </output>
      <output name="alarms" shape="n_alarm" feedthrough="in*">
        <description>One flag per alarm class (fault.target, or any), 1 raised, 0 not; 0 in a run the
          design failed.</description>
      </output>
      <output name="estimates" shape="n_est" feedthrough="in*">
        <description>Fault estimates, only where the design declares some.</description>
      </output>
      <output name="thresholds" shape="n_res" feedthrough="in*">
        <description>Only for a design of evaluation adaptive or cusum: the threshold its rule applied to
          each residual in this sample (its SI unit; NaN for a residual none applies to, and in a run the
          design failed), for the report to draw.</description>
      </output>
      <output name="failed" feedthrough="in*">
        <description>1 from the sample at which the design failed this run (raised, returned bad shapes,
          NaN), else 0; the error is recorded with the run.</description>
      </output>
      <role name="bus" types="bus" max="1">
        <description>The bus record listing the signals the design may read.</description>
      </role>
    </type>

    <type name="fdd.statespace">
      <description>A linear residual filter x+ = A x + B u, r = C x + D u read from a .npz or .mat file
        (v5/v7, or v7.3 HDF5), continuous (discretised at sample_time) or discrete, with a residual
        evaluation rule turning residuals into alarms. threshold, gain and drift give one value per
        residual (a single number for a single residual).</description>
      <parameter name="file" kind="text">
        <description>The filter file, relative to the folder of the file that holds the record: A, B, C,
          optional D, Ts (0 or absent: continuous; -1: discrete at sample_time), optional inputs and
          residuals (names).</description>
      </parameter>
      <parameter name="inputs" kind="text" default="">
        <description>The bus signal (record.port) of each filter input, separated by spaces; empty: the
          file's inputs.</description>
      </parameter>
      <parameter name="residual_names" kind="text" default="">
        <description>Names of the filter outputs, separated by spaces; empty: the file's, or r1 ..
          rN.</description>
      </parameter>
      <parameter name="residual_units" kind="text" default="">
        <description>The unit each residual is shown in (deg, deg/s, m, 1, ...), separated by spaces, one per
          residual; empty: shown as computed (SI).</description>
      </parameter>
      <parameter name="alarm_classes" kind="text" default="any">
        <description>One alarm class (raised when any residual fires) or one per residual: fault.target
          (jam.act_ail_li), fault, or any; separated by spaces.</description>
      </parameter>
      <parameter name="sample_time" dimension="time" default="0" min="0">
        <description>The design's sample time; 0: the file's (a continuous filter needs one).</description>
      </parameter>
      <parameter name="discretisation" kind="text" choices="zoh foh tustin" default="zoh">
        <description>How a continuous filter is discretised (scipy.signal.cont2discrete).</description>
      </parameter>
      <parameter name="initial" kind="text" choices="steady zero" default="steady">
        <description>steady: the state starts at the steady state of the first input sample (no start-up
          transient); zero: at zero.</description>
      </parameter>
      <parameter name="evaluation" kind="text" choices="threshold adaptive cusum" default="threshold">
        <description>threshold: |r| over threshold for confirmation_time; adaptive: threshold + gain *
          lowpass(|activity|, time_constant); cusum: two-sided CUSUM with drift and threshold.</description>
      </parameter>
      <parameter name="activity" kind="text" default="">
        <description>For adaptive evaluation: the filter input (record.port) whose filtered magnitude
          raises the threshold.</description>
      </parameter>
      <parameter name="version" kind="text" default="1">
        <description>The design's version, reported with its results.</description>
      </parameter>
      <parameter name="authors" kind="text" default="">
        <description>The design's authors, separated by semicolons.</description>
      </parameter>
      <parameter name="threshold" dimension="dimensionless" shape="n_res">
        <description>Alarm threshold per residual, in the residual's SI unit (the CUSUM decision threshold
          for cusum).</description>
      </parameter>
      <parameter name="confirmation_time" dimension="time" default="0" min="0">
        <description>Time a residual must stay over its threshold before the alarm rises.</description>
      </parameter>
      <parameter name="latch" dimension="dimensionless" default="0" min="0" max="1">
        <description>1: an alarm stays raised once raised; 0: it follows the decision.</description>
      </parameter>
      <parameter name="gain" dimension="dimensionless" shape="n_res" default="0">
        <description>Adaptive threshold: increase per unit of filtered |activity|.</description>
      </parameter>
      <parameter name="time_constant" dimension="time" default="1" min="0">
        <description>Adaptive threshold: time constant of the activity low-pass (> 0).</description>
      </parameter>
      <parameter name="drift" dimension="dimensionless" shape="n_res" default="0">
        <description>CUSUM: drift subtracted each sample, about half the change to detect.</description>
      </parameter>
      <input name="in*">
        <description>The filter inputs, in the order of its B and D columns (wired by the block).</description>
      </input>
      <output name="residuals" shape="n_res" feedthrough="in*">
        <description>The filter outputs r (NaN in a run the design failed).</description>
      </output>
      <output name="alarms" shape="n_alarm" feedthrough="in*">
        <description>One flag per alarm class, 1 raised, 0 not.</description>
      </output>
      <output name="thresholds" shape="n_res" feedthrough="in*">
        <description>Only for evaluation adaptive or cusum: the threshold applied to each residual in this
          sample, threshold + gain * lowpass(|activity|) (NaN for cusum, whose statistic is not an
          output).</description>
      </output>
      <output name="failed" feedthrough="in*">
        <description>1 from the sample at which the design failed this run, else 0.</description>
      </output>
      <role name="bus" types="bus" max="1">
        <description>The bus record listing the signals the filter may read.</description>
      </role>
    </type>
  </catalogue>
</fesdb>
