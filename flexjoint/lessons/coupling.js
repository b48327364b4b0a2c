// Twin of flexjoint/lessons/coupling.py: lesson 01's panel, what an ideal gear of ratio N does to
// the motor's quantities, computed in the browser.

import { solve } from "../core/exact.js";
import { Joint, motorTorque, reflectRotorInertia, rotorAngle } from "../core/model.js";
import { linspace } from "../core/numpy.js";
import { fmt } from "../core/pyformat.js";
import { real } from "../core/validate.js";
import { Curve, Plot } from "../view/chart.js";
import { View } from "../view/panel.js";
import { anglePlot, timeGrid } from "./common.js";

/** Rotor inertia of lesson 1's gear panel, kg m^2: Jm = 0.02 at N = 10 (coupling.GEAR_ROTOR_INERTIA). */
export const GEAR_ROTOR_INERTIA = 2.0e-4;

/**
 * Lesson 1's panel for slider values {N} (coupling.panel_view).
 * @param {{N?: number, J_rotor?: number, u?: number, theta_dot?: number, k?: number,
 *   twist?: number}} values gear ratio (> 0); rotor inertia, kg m^2; reflected motor
 *   torque, N m; joint-side motor speed, rad/s; stiffness, N m/rad; initial twist, rad
 * @returns {object} View
 */
export function panelView({ N = 10.0, J_rotor = GEAR_ROTOR_INERTIA, u = 0.5, theta_dot = 1.0, k = 8.0,
                            twist = 0.1 } = {}) {
  u = real(u, "u", "N m");
  theta_dot = real(theta_dot, "theta_dot", "rad/s");
  twist = real(twist, "twist", "rad");
  const Jm = reflectRotorInertia(J_rotor, N);
  const joint = new Joint({ k, Jm });
  const ratios = linspace(1.0, 40.0, 157);
  const top = Plot([
    Curve("inertia", "Jm = N² J_rotor", ratios, ratios.map((n) => n * n * J_rotor), "motor"),
    Curve("load_inertia", "Load inertia Jl", ratios, joint.Jl, "load", { dashed: true }),
    Curve("now", "Chosen N", N, Jm, "black", { marker: "o" })],
    "Gear ratio N (rotor turns per joint turn)", "Inertia (kg m²)");
  const r = solve(joint, timeGrid(0.5), { theta0: twist });
  const bottom = anglePlot(r);
  const phiDot = rotorAngle(theta_dot, N);
  const tau = motorTorque(u, N);
  return View(
    [top, bottom],
    `At N = ${fmt(N, 1)} the reflected motor inertia is ${fmt(Jm)} kg m² (top); the ` +
    "heavier the motor side, the less it moves in the release below.",
    [["Reflected motor inertia Jm (kg m²)", fmt(Jm)],
     ["Rotor torque τ_motor = u/N (N m)", fmt(tau)],
     ["Rotor speed φ̇ = N θ̇ (rad/s)", fmt(phiDot)],
     ["Rotor kinetic energy (J)", fmt(0.5 * J_rotor * (phiDot * phiDot))],
     ["Joint-side kinetic energy (J)", fmt(0.5 * Jm * (theta_dot * theta_dot))],
     ["Rotor power (W)", fmt(tau * phiDot)],
     ["Joint-side power (W)", fmt(u * theta_dot)],
     ["Twist natural frequency (Hz)", fmt(joint.natural_frequency_hz)]],
    `Torque, speed, energy and power for a reflected motor torque u = ${fmt(u, 2)} N m ` +
    `and a motor speed θ̇ = ${fmt(theta_dot, 2)} rad/s on the joint side.`);
}
