function [frames, t, fps] = svcvv_read_y4m (path, t0, layout)
  % [frames, t, fps] = svcvv_read_y4m (path[, t0[, layout]])
  %
  % The luma planes of a YUV4MPEG2 file (docs/interfaces.md section 3), for
  % svcvv_run's opts.frames and opts.frame_times:
  %   frames  h x w x n uint8, frames(1, :, k) the top row of frame k
  %   t       n x 1 s, frame k (1-based) at t0 + (k - 1) / fps, computed as
  %           msisim does (t0 + i * den / num)
  %   fps     the header's F token as a number
  % layout 'wh' returns frames w x h x n instead, each frame transposed (the
  % file's own byte order), for svcvv_run's and svcvv_vvp's opts.layout =
  % 'wh': no transpose here or in the MEX, half the memory for long videos.
  % 8-bit C mono, 4:2:0 (also when C is absent), C422 and C444; the chroma
  % planes are skipped. A malformed or truncated file is an error naming the
  % 0-based frame, as msisim's reader does.
  if (nargin < 2 || isempty (t0))
    t0 = 0;
  end
  if (nargin < 3)
    layout = 'hw';
  end
  if (~any (strcmp (layout, {'hw', 'wh'})))
    error ('svcvv:y4m', 'layout must be ''hw'' or ''wh''');
  end
  wh = strcmp (layout, 'wh');
  fid = fopen (path, 'r');
  if (fid < 0)
    error ('svcvv:y4m', '%s: cannot open', path);
  end
  cleanup = onCleanup (@() fclose (fid));
  hdr = fgetl (fid);
  if (~ischar (hdr) || ~strncmp (hdr, 'YUV4MPEG2 ', 10))
    error ('svcvv:y4m', '%s: not a YUV4MPEG2 file', path);
  end
  w = 0; h = 0; num = 0; den = 0; cs = '420';
  tok = strsplit (strtrim (hdr(11:end)), ' ');
  for i = 1:numel (tok)
    s = tok{i};
    if (isempty (s))
      continue;
    end
    switch (s(1))
      case 'W'
        w = str2double (s(2:end));
      case 'H'
        h = str2double (s(2:end));
      case 'F'
        r = sscanf (s(2:end), '%d:%d');
        if (numel (r) == 2)
          num = r(1); den = r(2);
        end
      case 'C'
        cs = s(2:end);
    end
  end
  if (~(w > 0 && h > 0 && num > 0 && den > 0))
    error ('svcvv:y4m', '%s: header lacks W, H or F: %s', path, hdr);
  end
  cw = ceil (w / 2); ch = ceil (h / 2);
  switch (cs)
    case 'mono'
      chroma = 0;
    case {'420', '420jpeg', '420paldv', '420mpeg2'}
      chroma = 2 * cw * ch;
    case '422'
      chroma = 2 * cw * h;
    case '444'
      chroma = 2 * w * h;
    otherwise
      error ('svcvv:y4m', '%s: colour space C%s not read (8-bit mono, 420, 422, 444 only)', path, cs);
  end
  fps = num / den;
  % one pass to count the frames, then one array
  planes = {};
  k = 0;
  while (true)
    line = fgetl (fid);
    if (~ischar (line))
      break;
    end
    if (~strncmp (line, 'FRAME', 5))
      error ('svcvv:y4m', '%s: frame %d: no FRAME header', path, k);
    end
    [y, cnt] = fread (fid, [w, h], 'uint8=>uint8');
    if (cnt ~= w * h)
      error ('svcvv:y4m', '%s: frame %d: truncated', path, k);
    end
    if (chroma > 0 && numel (fread (fid, chroma, 'uint8=>uint8')) ~= chroma)
      error ('svcvv:y4m', '%s: frame %d: truncated', path, k);
    end
    k = k + 1;
    if (wh)
      planes{k} = y;      % w x h: column r is the file's row r
    else
      planes{k} = y.';    % the file's rows (top first) become the array's rows
    end
  end
  frames = cat (3, planes{:});
  if (isempty (frames))
    frames = zeros (h, w, 0, 'uint8');
    if (wh)
      frames = zeros (w, h, 0, 'uint8');
    end
  end
  t = t0 + (0:k - 1)' * den / num;
end
