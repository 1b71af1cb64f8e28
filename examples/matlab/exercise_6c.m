% Craig, MATLAB Exercise 6C with the generated MATLAB functions: forward dynamics of the planar
% 3R arm of 6B for 4 s under the constant torques tau = (20, 5, 1) N m from theta0 = (-60, 90,
% 30) deg at rest, without gravity (the Robotics Toolbox's fdyn()). The arm's gravity g is folded
% into its generated code, so "no gravity" is M qdd + V = tau, that is forward dynamics with
% tau + G(theta): matlab_3r_forward_dynamics(theta, theta_dot, tau + matlab_3r_gravity_terms(theta)).
% Integrated by the classical Runge-Kutta method (6.117) with a step of 1 ms.
%
%   octave-cli examples/matlab/exercise_6c.m
%
% Uses generated/matlab_3r/matlab (or the folder in the variable symdyn_generated). With out_dir
% set it writes exercise_6c.csv there, one row per 10 ms: t, theta (3), theta_dot (3), kinetic energy.
here = fileparts(mfilename('fullpath'));
if ~exist('symdyn_generated', 'var')
  symdyn_generated = fullfile(here, '..', '..', 'generated');
end
addpath(fullfile(symdyn_generated, 'matlab_3r', 'matlab'));
tau = [20; 5; 1];
qdd = @(q, qd) matlab_3r_forward_dynamics(q, qd, tau + matlab_3r_gravity_terms(q));
f = @(x) [x(4:6); qdd(x(1:3), x(4:6))];
dt = 1e-3;
steps = 4000;
every = 10;
x = [deg2rad([-60; 90; 30]); 0; 0; 0];
data = zeros(steps / every + 1, 8);
data(1, :) = [0, x', matlab_3r_kinetic_energy(x(1:3), x(4:6))];
work = 0;
for k = 1:steps
  k1 = f(x);
  k2 = f(x + dt / 2 * k1);
  k3 = f(x + dt / 2 * k2);
  k4 = f(x + dt * k3);
  x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  if mod(k, every) == 0
    data(k / every + 1, :) = [k * dt, x', matlab_3r_kinetic_energy(x(1:3), x(4:6))];
  end
end
printf('6C: final angles [%.3f, %.3f, %.3f] deg, rates [%.4f, %.4f, %.4f] rad/s, kinetic energy %.4f J\n', ...
       rad2deg(x(1:3)), x(4:6), data(end, 8));
if exist('out_dir', 'var')
  dlmwrite(fullfile(out_dir, 'exercise_6c.csv'), data, 'precision', '%.17g');
end
if ~isempty(getenv('DISPLAY'))
  figure(); plot(data(:, 1), rad2deg(data(:, 2:4))); xlabel('t (s)'); ylabel('joint angle (deg)'); title('6C: joint angles');
  figure(); plot(data(:, 1), data(:, 5:7)); xlabel('t (s)'); ylabel('joint rate (rad/s)'); title('6C: joint rates');
end
