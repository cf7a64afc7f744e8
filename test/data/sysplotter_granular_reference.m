% Reference values for test/locomotion/test_table.py: GeometricSystemPlotter's own
% four_way_symmetry (unpatched) on its Granular_Local_Connection_Matrix.mat, in Octave.
% This driver is planar_kinematics' own; it only calls sysplotter's function.
%
%   octave-cli --no-gui --eval "addpath('<sysplotter>/ProgramFiles/Utilities'); \
%       sysplotter_granular_reference('<sysplotter>/UserFiles/GenericUser/Systems/Granular_Local_Connection_Matrix.mat', \
%       'sysplotter_granular_reference.csv')"
%
% One row per (mode, shape): mode (1 None, 2 3link, 3 EvenOdd), a1, a2, adot1, adot2,
% the six entries of A (X1 X2 Y1 Y2 T1 T2, lengthscale 1/3 as sysf_three_link_granular)
% and xi = -A adot (x, y, theta).
function sysplotter_granular_reference(mat_file, out_file)
  load(mat_file);   % alpha1 alpha2 Ax1 Ax2 Ay1 Ay2 Atheta1 Atheta2
  k = (1:40)';
  a1 = [0; 2.5; -2.5; 0.25; -1.0; 2.5; -2.5; 2.4999; 2.5 * sin(1.3 * k)];
  a2 = [0; -2.5; 2.5; 0.5; 1.1; 2.5; -2.5; -1.7; 2.5 * cos(0.7 * k + 0.2)];
  adot1 = cos(0.9 * (1:numel(a1))' + 0.3);
  adot2 = sin(1.7 * (1:numel(a1))' - 0.4);
  modes = {'None', '3link', 'EvenOdd'};
  rows = [];
  for m = 1:numel(modes)
    [~, X1, X2, Y1, Y2, T1, T2] = four_way_symmetry(alpha1, alpha2, Ax1, Ax2, Ay1, Ay2, ...
                                                    Atheta1, Atheta2, a1, a2, 1/3, modes{m});
    xi = -[X1 .* adot1 + X2 .* adot2, Y1 .* adot1 + Y2 .* adot2, T1 .* adot1 + T2 .* adot2];
    rows = [rows; m * ones(size(a1)), a1, a2, adot1, adot2, X1, X2, Y1, Y2, T1, T2, xi];
  end
  fid = fopen(out_file, 'w');
  fprintf(fid, '# mode,a1,a2,adot1,adot2,X1,X2,Y1,Y2,T1,T2,xi_x,xi_y,xi_theta\n');
  fprintf(fid, [repmat('%.17g,', 1, 13) '%.17g\n'], rows');
  fclose(fid);
end
