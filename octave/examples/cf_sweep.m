% cf_gain over the Fusion ride (its t, acc, gyro as in fusion_ride.m): how
% the complementary filter's tilt correction (the share of the tilt error
% corrected per 10 ms step) changes the gravity estimate and the SVC-VV
% against an upright room. The sweep is the five lines at the end.
%   octave-cli --path build/host/octave octave/examples/cf_sweep.m
raw = dlmread ('tests/data/fusion_sensor_data_slice.csv', ',', 1, 0);
t = raw(:, 1); a = raw(:, 5:7) * 9.80665; w = raw(:, 2:4) * (pi / 180);
acc = [a(:, 1), a(:, 3), -a(:, 2)]; gyro = [w(:, 1), w(:, 3), -w(:, 2)];
tilt = atan2d (acc(:, 2), acc(:, 1));            % the accelerometer's own tilt, deg
for g = [0 0.002 0.005 0.01 0.02 0.05 0.1]
  r = svcvv_run (t, acc, gyro, struct ('cf_gain', g, 'no_camera_vv', 'upright'));
  e = r.theta_g(end) - interp1 (t, tilt, r.t(end));   % at rest at the end
  printf ('cf_gain %5.3f: theta_g - tilt at the end %+6.2f deg, MSI_SVC-VV %.6f %%, MSI_SVC %.6f %%\n', g, e, r.msi_svcvv(end), r.msi_svc(end));
end
