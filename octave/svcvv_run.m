% out = svcvv_run (t, acc, gyro)
% out = svcvv_run (t, acc, gyro, opts)
%
% Run the helmet's two motion-sickness models (6 DoF SVC and SVC-VV) over
% a recording, through libsvcvv: the same rows as `msisim --out` for the
% same input (docs/octave.md). svcvv_run is the MEX file
% svcvv_run.mex beside this file; this file holds its help only.
%
% Arguments
%   t      n x 1 (or 1 x n) time in s, strictly increasing, 20..2000 Hz
%          (put onto the model's 10 ms grid unless opts.resample = 'off')
%   acc    n x 3 specific force in m/s^2, head frame (x right, y up,
%          z backward; upright and still: [0 9.81 0])
%   gyro   n x 3 angular velocity in rad/s, head frame
%   opts   struct, optional. The model's options, with '_' for '-':
%            engine        'fixed' (default) | 'double'
%            gravity       'cf' (default) | 'gyro-only'
%            hill_n        1..4 (2)
%            cf_gain       0..1 (0.01 per 10 ms step)
%            k_vc          0..99 1/s (2.5), the SVC-VV's K_vc (the SVC keeps 5)
%            k_vvc         0..99 1/s (2.5), the SVC-VV's K_vvc (the SVC keeps 0)
%            vv_scale      'paper' (default) | 'projected'
%            no_camera_vv  'na' (default: msi_svcvv NaN without a camera)
%                          | 'upright'
%            decimate      1..8 (2), the camera frames' decimation
%            vvp_border    'interior' (default) | 'reflect101'
%            vvp_kernel    'sobel' (default) | 'scharr' (double engine)
%            vvp_bins      'round' (default) | 'floor' (double engine)
%            vvp_method    'paper' (default: Algorithm 1) | 'vp3d' (the 3D
%                          visual vertical, roll and pitch; engine fixed,
%                          frames, not theta_vv; docs/vvp.md "vp3d")
%            vp3d_decimate  'auto' (default: vp3d's own k) | 1..8 (vp3d)
%            camera_intrinsics  [fx fy cx cy] pixels of the full frame
%                          (vp3d; default 'none': a 60 deg horizontal
%                          field of view, principal point at the centre)
%            camera        'auto' (default: a camera when camera input is
%                          given) | 'on' | 'off'
%            resample      'auto' (default) | 'off'
%            max_gap       s, > 0 and <= 3600 (1): the longest gap the grid fills
%            gap           'error' (default) | 'split': a longer gap ends the run or
%                          restarts the grid
%            strict        0 (default) | 1
%            gravity_check 'on' (default) | 'off'
%          values are strings or numbers. The camera, one of:
%            frames        h x w x n uint8 luma, frames(1, :, k) the top
%                          row of frame k (svcvv_read_y4m reads them)
%            frame_times   n x 1 s, on t's clock
%            layout        'hw' (default) | 'wh': frames is w x h x n,
%                          each frame transposed (the Y4M byte order),
%                          used in place without a copy
%          or
%            theta_vv      m x 1 deg, a visual vertical measured elsewhere
%            theta_vv_t    m x 1 s
%          or neither: no camera.
%
% Output
%   out    struct of column vectors, one row per model step (10 ms):
%            t                    s, the step's time
%            theta_vv             deg, the visual vertical the SVC-VV used
%                                 (90 without a camera)
%            theta_g              deg, atan2(g_y, g_x) of the gravity estimate
%            msi_svc, msi_svcvv   %, motion sickness incidence of each
%                                 model; msi_svcvv is NaN where it is not
%                                 available (no camera frame yet, the
%                                 newest more than 1 s old, no camera)
%            dv_svc, dv_svcvv     m/s^2, vertical conflict of each model
%            gx, gy, gz           m/s^2, gravity estimate (up), head frame
%            flags, status, imu_flags  bit flags (docs/msisim.md; status
%                                 as on CAN, docs/can.md)
%            msdv_z               m/s^1.5, ISO 2631-1 motion sickness dose
%          and with vvp_method 'vp3d' three more (msisim --vvp-method vp3d):
%            theta_vv_pitch       deg, the held vp3d pitch, + camera
%                                 looking down (0 before an estimate)
%            theta_g_pitch        deg, asin(g_z / |g|), + head pitched down
%            vv_conf              0..1, the held vp3d confidence
%
% Errors have ids: svcvv:nargin, svcvv:badClass, svcvv:badShape,
% svcvv:badOptions, svcvv:unknownOption, svcvv:badOptionValue,
% svcvv:badFrame, svcvv:imu, svcvv:frames, svcvv:thetaVV, svcvv:run (the
% library's message), svcvv:noMemory.
%
% Example (a still, upright head for 60 s; then a recording with video):
%   t = (0:5999)' * 0.01;
%   acc = repmat ([0 9.81 0], numel (t), 1);
%   out = svcvv_run (t, acc, zeros (numel (t), 3), struct ('engine', 'double'));
%   plot (out.t, out.msi_svc);            % stays at 0 %: no motion
%   % a ridegen ride with its video:
%   %   [t, acc, gyro] = svcvv_read_imu ('ride.csv');
%   %   [frames, ft] = svcvv_read_y4m ('ride.y4m');
%   %   out = svcvv_run (t, acc, gyro, struct ('frames', frames, 'frame_times', ft));
%
% See also: svcvv_vvp, svcvv_read_imu, svcvv_read_y4m.
function out = svcvv_run (varargin)
  error ('svcvv:noMex', ['svcvv_run.mex is not built or not on the path beside ' ...
                         'svcvv_run.m (make octave)']);
end
