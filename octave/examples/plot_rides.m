% The Octave plot of docs/octave.md: a LAD and a WAD ride (ridegen, the
% demo's 2.5 min rides) through svcvv_run with their videos, theta_vv and
% theta_g above, both models' MSI below, written as an SVG.
%   octave-cli --path build/host/octave octave/examples/plot_rides.m DIR OUT.svg
% (DIR holds lad.csv, lad.y4m, wad.csv, wad.y4m; host_sim/scripts/octave_plot.sh)
args = argv ();
dir = args{1}; out = args{2};
warning ('off', 'Octave:gnuplot-graphics');     % the only toolkit without a display
graphics_toolkit ('gnuplot');
fig = figure ('visible', 'off', 'position', [0 0 900 600]);
msi_end = [];
col = struct ('lad', [0.12 0.47 0.71], 'wad', [0.84 0.15 0.16]);
for c = {'lad', 'wad'}
  raw = dlmread (fullfile (dir, [c{1} '.csv']), ',', 1, 0);
  [frames, ft] = svcvv_read_y4m (fullfile (dir, [c{1} '.y4m']));
  r = svcvv_run (raw(:, 1), raw(:, 2:4), raw(:, 5:7), struct ('frames', frames, 'frame_times', ft));
  k = 1:10:numel (r.t);                          % every 0.1 s: a small SVG
  m = r.t(k) / 60;
  subplot (2, 1, 1); hold on;
  plot (m, r.theta_vv(k), 'color', col.(c{1}), 'linewidth', 1);
  plot (m, r.theta_g(k), '--', 'color', col.(c{1}) * 0.6, 'linewidth', 1);
  subplot (2, 1, 2); hold on;
  plot (m, r.msi_svcvv(k), 'color', col.(c{1}), 'linewidth', 2);
  plot (m, r.msi_svc(k), '--', 'color', col.(c{1}) * 0.6, 'linewidth', 1);
  msi_end(end + 1:end + 2) = [r.msi_svcvv(end), r.msi_svc(end)];
  printf ('%s: %d steps, %d frames, MSI at the end: SVC-VV %.3f %%, SVC %.3f %%\n', upper (c{1}), ...
          numel (r.t), size (frames, 3), r.msi_svcvv(end), r.msi_svc(end));
end
subplot (2, 1, 1);
ylabel ('angle (deg)'); grid on; ylim ([60 120]); set (gca, 'fontsize', 9);
lab = {'theta_vv solid', 'theta_g dashed', 'LAD blue', 'WAD red'};
for i = 1:4
  text (2.55, 112 - 8 * i, lab{i}, 'fontsize', 9, 'interpreter', 'none');
end
subplot (2, 1, 2);
xlabel ('time (min)'); ylabel ('MSI (%)'); grid on; set (gca, 'fontsize', 9);
text (2.55, msi_end(1), 'LAD SVC-VV', 'fontsize', 9);
text (2.55, msi_end(3), 'WAD SVC-VV', 'fontsize', 9);
text (2.55, (msi_end(2) + msi_end(4)) / 2 + 0.04, 'SVC (dashed)', 'fontsize', 9);
xlim ([0 2.9]);
subplot (2, 1, 1); xlim ([0 2.9]);
print (fig, '-dsvg', '-S900,600', out);
printf ('wrote %s\n', out);
