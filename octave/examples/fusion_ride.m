% A recorded ride: the x-io Fusion sample (tests/data, 60 s, a board held
% still and then turned by hand), read with dlmread and converted as
% msisim's seven import options do (docs/msisim.md, "Other loggers' files").
%   octave-cli --path build/host/octave octave/examples/fusion_ride.m
raw = dlmread ('tests/data/fusion_sensor_data_slice.csv', ',', 1, 0);
t = raw(:, 1);                                   % Time (s)
a = raw(:, 5:7) * 9.80665;                       % Accelerometer X..Z (g) -> m/s^2
w = raw(:, 2:4) * (pi / 180);                    % Gyroscope X..Z (deg/s) -> rad/s
acc = [a(:, 1), a(:, 3), -a(:, 2)];              % --axis-remap x=x,y=z,z=-y:
gyro = [w(:, 1), w(:, 3), -w(:, 2)];             % the board's z up is the head's y
r = svcvv_run (t, acc, gyro, struct ('no_camera_vv', 'upright'));
printf ('%d samples at %.1f Hz -> %d steps of 10 ms (t %.2f .. %.2f s)\n', ...
        numel (t), (numel (t) - 1) / (t(end) - t(1)), numel (r.t), r.t(1), r.t(end));
printf ('theta_g %.1f .. %.1f deg; at the end: MSI_SVC %.4f %%, MSI_SVC-VV %.4f %% (upright room), MSDV_z %.3f m/s^1.5\n', ...
        min (r.theta_g), max (r.theta_g), r.msi_svc(end), r.msi_svcvv(end), r.msdv_z(end));
n = svcvv_run (t, acc, gyro);                    % no camera: the SVC-VV is not available
printf ('without no_camera_vv: msi_svcvv NaN in %d of %d rows\n', sum (isnan (n.msi_svcvv)), numel (n.t));
