# The same DC motor as a transfer function: K / ((J s + b)(L s + R) + K^2)
plant:
  type: transfer_function
  parameters: {J: 0.01, b: 0.1, K: 0.01, R: 1.0, L: 0.5}
  numerator: [K]
  denominator: [J*L, J*R + b*L, b*R + K^2]
  inputs: [voltage]
  outputs: [speed]
  actuators:
    voltage: {min: -12, max: 12}
