% Craig, MATLAB Exercise 6B with the generated MATLAB functions: the joint torques of the planar
% 3R arm (L = (4, 3, 2) m, m = (20, 15, 10) kg, Izz = (0.5, 0.2, 0.1) kg m^2, gravity -Y) at
% theta = (10, 20, 30) deg, theta_dot = (1, 2, 3) rad/s, theta_ddot = (0.5, 1, 1.5) rad/s^2, and
% the gravity load alone (the Robotics Toolbox's rne() and gravload()).
%
%   octave-cli examples/matlab/exercise_6b.m
%
% Uses generated/matlab_3r/matlab (or the folder in the variable symdyn_generated). With out_dir
% set it writes exercise_6b.csv there: tau on the first row, G on the second.
here = fileparts(mfilename('fullpath'));
if ~exist('symdyn_generated', 'var')
  symdyn_generated = fullfile(here, '..', '..', 'generated');
end
addpath(fullfile(symdyn_generated, 'matlab_3r', 'matlab'));
theta = deg2rad([10; 20; 30]);
theta_dot = [1; 2; 3];
theta_ddot = [0.5; 1; 1.5];
tau = matlab_3r_inverse_dynamics(theta, theta_dot, theta_ddot);
G = matlab_3r_gravity_terms(theta);
printf('6B: tau = [%.6f, %.6f, %.6f] N m\n', tau);
printf('6B: gravity load G = [%.6f, %.6f, %.6f] N m\n', G);
if exist('out_dir', 'var')
  dlmwrite(fullfile(out_dir, 'exercise_6b.csv'), [tau'; G'], 'precision', '%.17g');
end
