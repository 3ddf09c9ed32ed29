# Inverted pendulum on a cart: a point mass m at distance l above a cart of mass M driven by a
# force F; theta is measured from upright, so theta = 0 is the (unstable) equilibrium.
plant:
  type: ode
  states: [x, v, theta, omega]
  inputs: [F]
  parameters:
    M: 0.5      # cart, kg
    m: 0.2      # pendulum, kg
    l: 0.3      # pivot to mass, m
    g: 9.81
    b: 0.1      # cart friction, N s/m
  definitions:
    s: sin(theta)
    c: cos(theta)
    xdd: (F - b*v + m*s*(l*omega^2 - g*c)) / (M + m*s^2)
  derivatives:
    x: v
    v: xdd
    theta: omega
    omega: (g*s - xdd*c) / l
  outputs:
    cart_position_m: x
    angle_rad: theta
  initial_state: {theta: 0.1}
  actuators:
    F: {min: -20, max: 20}
  divergence_bounds:
    theta: [-1.2, 1.2]
