<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="2026.12.14-1">
  <description>The record type of Monte Carlo campaigns (fes.campaign): which scenarios and designs, how many
    runs, how they are sampled, chunked and logged. The uncertainties themselves, correlated ones included,
    belong to the scenario's records.</description>
  <catalogue>
    <description>Campaigns run with fes campaign run.</description>

    <type name="campaign">
      <description>Scenarios x designs x samples. Every passive design of the campaign reads the same simulation
        of a run; a closed-loop design (its outputs feed back into the aircraft) gets a simulation of its own
        with the same uncertainties and noise. Run i of the campaign draws every random number from
        SeedSequence(seed, spawn_key=(case, stream)), so results do not depend on chunking, workers or
        order.</description>
      <parameter name="samples" dimension="dimensionless" default="1" min="1" integer="1">
        <description>Monte Carlo samples per scenario (random, lhs), or repetitions per grid point (grid), each
          repetition with its own noise and draws of the dimensions that are not on the grid.</description>
      </parameter>
      <parameter name="sampling" kind="text" default="random" choices="random lhs grid">
        <description>random: independent draws per run; lhs: a Latin hypercube over the scenario's uncertain
          dimensions (scipy.stats.qmc), one design per scenario; grid: a full factorial over the grid
          axes (a parametric sweep such as detection time against fault size).</description>
      </parameter>
      <parameter name="grid" kind="text" default="">
        <description>Grid axes, DIMENSION=LEVELS separated by spaces, each DIMENSION a sampling dimension of the
          scenario (record.param, or record.joint[k] for a joint uncertainty). The levels span the
          dimension's support end to end: a uniform fault size on [1, 5] deg with 5 levels gives 1, 2, 3, 4,
          5 deg. Grid dimensions need bounded distributions.</description>
      </parameter>
      <parameter name="seed" dimension="dimensionless" default="0" min="0" integer="1">
        <description>Campaign seed: every uncertainty draw and noise stream of every run derives from it.</description>
      </parameter>
      <parameter name="chunk_size" dimension="dimensionless" default="25" min="1" integer="1">
        <description>Runs per chunk of work (simulated in lock-step; model set-up is paid once per chunk).
          Fixed by the campaign, never by the number of workers; no result depends on it.</description>
      </parameter>
      <parameter name="nominal" dimension="dimensionless" default="1" min="0" max="1" integer="1">
        <description>1: each scenario also gets one nominal run (no uncertainty, no noise), the reference the
          repetitions are plotted against; 0: none.</description>
      </parameter>
      <parameter name="log" kind="text" default="">
        <description>Signals to keep as traces, record.port separated by spaces (glob patterns allowed), each
          in the scenarios that have it (a pattern must match in one of them); empty: the scenario's own log
          list.</description>
      </parameter>
      <parameter name="decimation" dimension="dimensionless" default="0" min="0" integer="1">
        <description>Keep every n-th base step of the traces (stored as float32); 0: the scenario's decimation.
          Alarm events are always timed at the designs' full rate.</description>
      </parameter>
      <parameter name="log_designs" dimension="dimensionless" default="1" min="0" max="1" integer="1">
        <description>1: also keep every design's residuals, alarms and estimates as traces.</description>
      </parameter>
      <parameter name="masking_time" dimension="time" default="0" min="0">
        <description>Time after the start during which alarms do not count (trim transients), applied by the
          figures of merit.</description>
      </parameter>
      <parameter name="duration" dimension="time" default="0" min="0">
        <description>Simulated time per run; 0: each scenario's duration.</description>
      </parameter>
      <parameter name="purpose" kind="text" default="other" choices="tuning assessment sweep other">
        <description>What the campaign is for: thresholds are tuned on a tuning campaign, scores come from an
          assessment campaign with other seeds; reported with the results.</description>
      </parameter>
      <role name="scenario" types="scenario">
        <description>A scenario the campaign runs (a scenario record); several in file order.</description>
      </role>
      <role name="design">
        <description>An FDD design record the campaign adds to every scenario; several in file order.</description>
      </role>
    </type>
  </catalogue>
</fesdb>
