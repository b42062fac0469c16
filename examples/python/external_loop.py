"""A robot's control loop around mobman.Controller: a template.

Every tick the loop reads the robot's state, calls the controller and sends the torques. Here
the robot is simulated in Python: mobman's own plant (the model terms of mobman.inspect),
integrated by scipy between the ticks with the torques held, as a drive holds its command. On
a real robot, `read_state` and `send` are the driver's (or a ROS node's subscriptions and
publishers) and `wait_until` is the loop's timer. The controller is the scenario's: the paper
circle for 2 s with a 1 kHz controller and the inertia-shaped gain K_d = 100 M_c*.

    python examples/python/external_loop.py      # needs mobman (docs/python.md), numpy, scipy
"""

import numpy as np
from scipy.integrate import solve_ivp

import mobman

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib


class SimulatedRobot:
    """mobman's plant: q̇ = (G η, q̇_r), M_c* ẇ + C_c* w + D_c* + F_c* = (Gᵀ B u, τ)."""

    def __init__(self, scenario):
        self.scenario, self.n = scenario, scenario.joints
        start = tomllib.loads(scenario.to_toml())["initial"]  # at rest at [initial]
        q0 = [*start["pose"], 0.0, 0.0, *start["arm"]]  # x, y, θ, φ1, φ2, q1..qn
        self.t, self.z = 0.0, np.concatenate([q0, np.zeros(3 + self.n)])  # z = (q, w)
        self.torques = np.zeros(2 + self.n)  # (u1, u2, τ1..τn), held between ticks

    def rates(self, t, z):
        q, w = z[: 5 + self.n], z[5 + self.n :]
        m = mobman.inspect(self.scenario, q, w)
        g = m["G"]
        # B = [e4 e5]: u1, u2 drive the wheel angles, so Gᵀ B u = (rows φ1, φ2 of G)ᵀ u.
        force = np.concatenate([g[3:5].T @ self.torques[:2], self.torques[2:]])
        dw = np.linalg.solve(m["M_c"], force - m["C_c"] @ w - m["D_c"] - m["F_c"])
        return np.concatenate([g @ w[:3], w[3:], dw])

    def read_state(self):
        """The measured q and q̇ (5 + n each). A robot: x, y, θ and their rates from odometry
        or localization, φ1, φ2 the mean wheel angle of each side from the encoders, q_r from
        the joint encoders; q̇ as measured (the controller finds η by least squares)."""
        q = self.z[: 5 + self.n].copy()
        return q, self.rates(self.t, self.z)[: 5 + self.n]

    def send(self, u, tau):
        """A robot: the side drives' torques (u1 left, u2 right) and the joints' efforts."""
        self.torques = np.concatenate([u, tau])

    def wait_until(self, t):
        """A robot: sleep until the next tick. Here: integrate the plant there."""
        sol = solve_ivp(self.rates, (self.t, t), self.z, rtol=1e-9, atol=1e-11)
        self.t, self.z = t, sol.y[:, -1]


def main():
    text = mobman.Scenario.default().to_toml().replace("kd = 300.0", "kd_inertia = 100.0")
    scenario = mobman.Scenario.from_toml(text).with_values(
        {"duration": 2.0, "sensing.rate": 1000.0}
    )
    controller = mobman.Controller(scenario)  # needs sensing.rate
    robot = SimulatedRobot(scenario)
    circle = tomllib.loads(scenario.to_toml())["trajectory"]
    radius, rate = circle["radius"], circle["rate"]

    ticks = round(scenario.duration * controller.rate)
    error = np.zeros(ticks + 1)
    for k in range(ticks + 1):
        t = k / controller.rate  # the loop's clock: the desired motion starts at t = 0
        q, qdot = robot.read_state()  # a ROS node: the latest odometry and joint states
        desired = radius * np.array([np.sin(rate * t), 1.0 - np.cos(rate * t)])
        error[k] = np.hypot(*(q[:2] - desired))  # = sqrt(x_e² + y_e²)
        if k == ticks:
            break
        command = controller.step(t, q, qdot)  # u (2), tau (n), saturated
        robot.send(command.u, command.tau)  # a ROS node: publish the effort commands
        robot.wait_until((k + 1) / controller.rate)  # a ROS node: the timer's next call

    # The same loop in mobman's simulator, its BDF as tight as scipy here.
    reference = mobman.run(scenario.with_values({"solver.rtol": 1e-10})).columns
    ref_error = np.hypot(reference["x_e"], reference["y_e"])
    print(f"{ticks} ticks at {controller.rate:g} Hz, controller state {controller.state}")
    for t in (0.0, 0.5, 1.0, 1.5, 2.0):
        print(f"t = {t:3.1f} s  position error {error[round(t * controller.rate)]:.6f} m")
    ours = np.interp(reference["t"], np.arange(ticks + 1) / controller.rate, error)
    rms, gap = np.sqrt(np.mean(error**2)), np.max(np.abs(ours - ref_error))
    print(f"RMS position error {rms:.6f} m; at most {gap:.1e} m from mobman.run's")


if __name__ == "__main__":
    main()
