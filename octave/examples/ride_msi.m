% One ride per process, for job arrays and GNU parallel: reads RIDE.csv
% (t,ax,ay,az,wx,wy,wz) and, when it exists, RIDE.y4m beside it, runs
% svcvv_run and writes RIDE_msi.csv (t, msi_svc, msi_svcvv; an empty field
% where msi_svcvv is NaN, as msisim writes it). Prints one summary line.
%   octave-cli --path build/host/octave octave/examples/ride_msi.m RIDE.csv [OPTION=VALUE ...]
% OPTION=VALUE pairs are svcvv_run options (cf_gain=0.05, engine=double).
args = argv ();
csv = args{1};
opts = struct ();
for i = 2:numel (args)
  kv = strsplit (args{i}, '=');
  v = str2double (kv{2});
  if (isnan (v))
    v = kv{2};
  end
  opts.(kv{1}) = v;
end
[t, acc, gyro] = svcvv_read_imu (csv);
y4m = regexprep (csv, '\.csv$', '.y4m');
if (exist (y4m, 'file'))
  [opts.frames, opts.frame_times] = svcvv_read_y4m (y4m);
end
r = svcvv_run (t, acc, gyro, opts);
out = regexprep (csv, '\.csv$', '_msi.csv');
fid = fopen (out, 'w');
fprintf (fid, 't,msi_svc,msi_svcvv\n');
for k = 1:numel (r.t)
  if (isnan (r.msi_svcvv(k)))
    fprintf (fid, '%.2f,%.6f,\n', r.t(k), r.msi_svc(k));
  else
    fprintf (fid, '%.2f,%.6f,%.6f\n', r.t(k), r.msi_svc(k), r.msi_svcvv(k));
  end
end
fclose (fid);
printf ('%s: %d steps, MSI at the end SVC %.3f %%, SVC-VV %.3f %%\n', csv, numel (r.t), r.msi_svc(end), r.msi_svcvv(end));
