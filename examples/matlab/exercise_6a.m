% Craig, MATLAB Exercise 6A with the generated MATLAB functions: inverse dynamics of the steel
% planar 2R arm in a resolved-rate scheme. theta0 = (10, 90) deg, commanded tip velocity
% xdot = (0, 0.5) m/s in {0}, 1 s with a control step of 0.01 s:
%   theta_dot = J^-1 xdot, theta_ddot = -J^-1 Jdot theta_dot, tau = M theta_ddot + V + G,
% first without gravity (g = 0), then with gravity along -Y.
%
%   octave-cli examples/matlab/exercise_6a.m
%
% Uses generated/planar_2r_steel/matlab (or the folder holding NAME/matlab given in the variable
% symdyn_generated). With out_dir set it writes exercise_6a_<case>.csv there, one row per step:
% t, theta (2), theta_dot (2), theta_ddot (2), x, y, phi, tau (2); with a display it plots.
here = fileparts(mfilename('fullpath'));
if ~exist('symdyn_generated', 'var')
  symdyn_generated = fullfile(here, '..', '..', 'generated');
end
addpath(fullfile(symdyn_generated, 'planar_2r_steel', 'matlab'));
cases = {'nogravity', 0, 'without gravity'; 'gravity', 9.81, 'with gravity -Y'};
dt = 0.01;
steps = 100;
xdot = [0; 0.5];
for c = 1:rows(cases)
  p = planar_2r_steel_params('g', cases{c, 2});
  theta = deg2rad([10; 90]);
  data = zeros(steps + 1, 12);
  for k = 0:steps
    J = planar_2r_steel_jacobian(theta, p);
    theta_dot = J \ xdot;
    h = 1e-6;  % Jdot = dJ/dt along theta_dot
    Jdot = (planar_2r_steel_jacobian(theta + h * theta_dot, p) - planar_2r_steel_jacobian(theta - h * theta_dot, p)) / (2 * h);
    theta_ddot = -(J \ (Jdot * theta_dot));
    tau = planar_2r_steel_inverse_dynamics(theta, theta_dot, theta_ddot, p);
    T = planar_2r_steel_forward_kinematics(theta, p);
    data(k + 1, :) = [k * dt, theta', theta_dot', theta_ddot', T(1, 4), T(2, 4), atan2(T(2, 1), T(1, 1)), tau'];
    theta = theta + theta_dot * dt;  % resolved-rate update
  end
  printf('6A %s: tau(0) = [%.4f, %.4f] N m, tau(1 s) = [%.4f, %.4f] N m; tip from (%.4f, %.4f) to (%.4f, %.4f) m\n', ...
         cases{c, 3}, data(1, 11:12), data(end, 11:12), data(1, 8:9), data(end, 8:9));
  if exist('out_dir', 'var')
    dlmwrite(fullfile(out_dir, ['exercise_6a_' cases{c, 1} '.csv']), data, 'precision', '%.17g');
  end
  if ~isempty(getenv('DISPLAY'))
    t = data(:, 1);
    titles = {'joint angles (deg)', 'joint rates (rad/s)', 'joint accelerations (rad/s^2)', 'x, y (m), phi (rad)', 'joint torques (N m)'};
    columns = {2:3, 4:5, 6:7, 8:10, 11:12};
    for f = 1:5
      figure();
      values = data(:, columns{f});
      if f == 1
        values = rad2deg(values);
      end
      plot(t, values);
      xlabel('t (s)');
      ylabel(titles{f});
      title(['6A ' cases{c, 3}]);
    end
  end
end
