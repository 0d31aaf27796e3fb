% The lab's vertical test (In1) through svcvv_run: a 0.2 Hz vertical
% sinusoid of 0.234 g RMS for 7200 s, no rotation, the lab's gyro-only
% gravity and Hill exponent 2, against their published MSI of the
% vestibular-only SVC (docs/model.md, "Against the lab's In1 numbers").
%   octave-cli --path build/host/octave octave/examples/vertical_test.m
t = 0.01 * (0:720000)';                                   % 100 Hz, 7200 s
fy = 9.81 + 9.81 * sqrt (2) * 0.234 * sin (2 * pi * 0.2 * t);
f = [zeros(size (t)), fy, zeros(size (t))];
w = zeros (numel (t), 3);
in1 = [60 0.213036; 600 14.333333; 1800 50.562003; 7200 70.989271];
for engine = {'fixed', 'double'}
  r = svcvv_run (t, f, w, struct ('gravity', 'gyro-only', 'engine', engine{1}));
  for i = 1:rows (in1)
    k = find (r.t == in1(i, 1));
    printf ('%-6s MSI_SVC at %4d s: %9.6f %%   In1 %9.6f %%   diff %+.1e\n', ...
            engine{1}, in1(i, 1), r.msi_svc(k), in1(i, 2), r.msi_svc(k) - in1(i, 2));
  end
end
