% What tests/test_octave.sh runs under valgrind: every path of the MEX
% functions once on a short ride (argv: DIR with ride.csv, ride.y4m): good
% runs of both engines with frames (both layouts) and with theta_vv,
% svcvv_read_imu, svcvv_vvp, every bad
% input of bad_inputs.m, and leak_selftest(), a MEX that leaks one run on
% purpose (the log must show that leak and no other of ours).
args = argv ();
raw = dlmread (fullfile (args{1}, 'ride.csv'), ',', 1, 0);
rt = raw(:, 1); racc = raw(:, 2:4); rgyro = raw(:, 5:7);
[frames, ftimes] = svcvv_read_y4m (fullfile (args{1}, 'ride.y4m'));
r = svcvv_run (rt, racc, rgyro, struct ('frames', frames, 'frame_times', ftimes));
d = svcvv_run (rt, racc, rgyro, struct ('frames', frames, 'frame_times', ftimes, 'engine', 'double'));
[fwh, ~] = svcvv_read_y4m (fullfile (args{1}, 'ride.y4m'), 0, 'wh');
w = svcvv_run (rt, racc, rgyro, struct ('frames', fwh, 'frame_times', ftimes, 'layout', 'wh'));
v = svcvv_vvp (frames);
vw = svcvv_vvp (fwh, struct ('layout', 'wh'));
tv = svcvv_run (rt, racc, rgyro, struct ('theta_vv', v.theta, 'theta_vv_t', ftimes, 'no_camera_vv', 'upright'));
[bad, badcsv] = bad_inputs (rt, racc, rgyro, frames, ftimes);
nraised = 0;
for i = 1:size (bad, 1)
  try
    bad{i, 2} ();
  catch err
    nraised = nraised + strcmp (err.identifier, bad{i, 1});
  end
end
delete (badcsv);
[t2, a2, g2] = svcvv_read_imu (fullfile (args{1}, 'ride.csv'));
r2 = svcvv_run (t2, a2, g2, struct ('frames', frames, 'frame_times', ftimes));
leak_selftest ();
lib = unique (regexp (fileread ('/proc/self/maps'), '[^ \n]*libsvcvv[.]so', 'match'));
printf ('leak-run: library %s\n', strjoin (lib, ' '));
printf ('leak-run: %d rows, %d frames, %d of %d bad inputs raised their id, rerun identical %d\n', ...
        numel (r.t), size (frames, 3), nraised, size (bad, 1), isequaln (r, r2) && isequaln (r, w) && isequal (v, vw));
