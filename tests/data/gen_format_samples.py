#!/usr/bin/env python3
"""Write the self-made logger-format samples in tests/data (see each
<name>.README.md). Known motion, the same for every file: the device upright,
yawing about its vertical (y) axis at w_y = 0.5 sin(2 pi 0.5 t) rad/s, specific
force (0, g, 0) plus a 0.2 m/s^2 sway along x at 1 Hz. Deterministic (no
random numbers); run from the repository root: python3 tests/data/gen_format_samples.py
"""
import math, os

G = 9.80665
D = 'tests/data'

def motion(t):
    f = (0.2 * math.sin(2 * math.pi * t), G, 0.0)
    w = (0.0, 0.5 * math.sin(math.pi * t), 0.0)
    return f, w

def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w', newline='') as fp:
        fp.write(text)

# EuRoC / ASL imu0/data.csv: 200 Hz, 19-digit ns epoch times, gyro then acc.
T0 = 1403636579758555392
rows = ['#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],'
        'a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]']
for i in range(400):
    ns = T0 + i * 5000000
    f, w = motion(i * 0.005)
    rows.append('%d,%s' % (ns, ','.join('%.17g' % v for v in w + f)))
write(D + '/euroc_imu0_data.csv', '\n'.join(rows) + '\n')

# The blank-separated text variant: 100 Hz.
rows = ['# timestamp[ns] w.x w.y w.z a.x a.y a.z']
for i in range(150):
    ns = T0 + i * 10000000
    f, w = motion(i * 0.01)
    rows.append('%d %s' % (ns, ' '.join('%.9f' % v for v in w + f)))
write(D + '/euroc_imu.txt', '\n'.join(rows) + '\n')

# Sensor Logger: time (ns epoch), seconds_elapsed, then z, y, x.
SL0 = 1698501144401773000
def sl(path, n, fn):
    rows = ['time,seconds_elapsed,z,y,x']
    for i in range(n):
        t = i * 0.01
        z, y, x = fn(t)[::-1]
        rows.append('%d,%.9f,%.9f,%.9f,%.9f' % (SL0 + i * 10000000, 0.2 + t, z, y, x))
    write(path, '\n'.join(rows) + '\n')

A = D + '/sensorlogger_android'
write(A + '/Metadata.csv', 'version,device name,recording time,platform,standardisation\n'
      '3,sample,2023-10-28_13-52-24,android,false\n')
sl(A + '/TotalAcceleration.csv', 200, lambda t: motion(t)[0])
sl(A + '/Accelerometer.csv', 200, lambda t: (motion(t)[0][0], 0.0, 0.0))  # gravity removed: not used
sl(A + '/Gyroscope.csv', 200, lambda t: motion(t)[1])
I = D + '/sensorlogger_ios'
write(I + '/Metadata.csv', 'version,device name,recording time,platform,standardisation\n'
      '3,sample,2023-10-28_13-52-24,ios,false\n')
sl(I + '/AccelerometerUncalibrated.csv', 200, lambda t: tuple(-v / G for v in motion(t)[0]))
sl(I + '/Gyroscope.csv', 200, lambda t: motion(t)[1])

# phyphox: quoted header names, seconds since the start, with-g accelerometer.
P = D + '/phyphox'
def ph(path, hdr, n, fn):
    rows = [','.join('"%s"' % h for h in hdr)]
    for i in range(n):
        t = 0.0123 + i * 0.01
        v = fn(t)
        rows.append('%.9E,%s' % (t, ','.join('%.9E' % x for x in v + (math.sqrt(sum(x * x for x in v)),))))
    write(path, '\n'.join(rows) + '\n')
ph(P + '/Accelerometer.csv', ['Time (s)', 'Acceleration x (m/s^2)', 'Acceleration y (m/s^2)',
   'Acceleration z (m/s^2)', 'Absolute acceleration (m/s^2)'], 200, lambda t: motion(t)[0])
ph(P + '/Gyroscope.csv', ['Time (s)', 'Gyroscope x (rad/s)', 'Gyroscope y (rad/s)',
   'Gyroscope z (rad/s)', 'Absolute (rad/s)'], 200, lambda t: motion(t)[1])
