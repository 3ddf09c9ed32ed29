# First-order thermal process with dead time: K e^{-L s} / (tau s + 1), heater power (%) in,
# temperature rise (K) out.
plant:
  type: transfer_function
  parameters:
    K: 0.5      # K per % of heater power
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
