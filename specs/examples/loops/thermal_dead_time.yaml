# The closed loop of specs/examples/thermal_dead_time.yaml (docs/loops.md): a first-order process
# with dead time, K e^{-15 s} / (120 s + 1), heater power (%) in, temperature rise (K) out, a
# 0.0625 K sensor, a set-point step of 20 K at 10 s and a heat loss of 4 % of heater power from
# 400 s on. The PID baseline is the SIMC PI for tau_c = L = 15 s: Kc = tau / (K (tau_c + L)) = 8 %/K,
# Ti = tau = 120 s. The fuzzy controller's gains were picked by hand from a coarse grid (GU 5, 10,
# 20; error gain 0.02, 0.05; change gain 0.5, 1, 2) for the least IAE with overshoot under 2 %.
name: thermal_dead_time
duration_s: 800
plant:
  type: transfer_function
  parameters:
    K: 0.5                                     # K per % of heater power
    tau: {value: 120.0, relative_sigma: 0.1}   # s
  numerator: [K]
  denominator: [tau, 1]
  inputs: [heater_pct]
  outputs: [temperature_rise_k]
  dead_time_s: 15
  actuators:
    heater_pct: {min: 0, max: 100}
  sensors:
    temperature_rise_k: {quantum: 0.0625}
reference: {type: step, at_s: 10, to: 20}
disturbances:
  - {input: heater_pct, signal: {type: step, at_s: 400, to: -4}}
controller:
  inputs:
    error: {source: error, gain: 0.02}                          # 50 K of error is the term PB
    change_of_error: {source: change_of_error, gain: 1, filter_s: 4}
  outputs:
    du: {drives: heater_pct, mode: incremental, gain: 10}       # 10 % per unit of du and period
pid: {kp: 8, ki: 0.0666667, anti_windup: clamping}
objective: {iae: 1, overshoot_pct: 1}
