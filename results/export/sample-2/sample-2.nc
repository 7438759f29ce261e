(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=path)
(design sample-2 from sample-2.toml, geometry id f5b337d9afc41fd6)
(tube OD 2.3000 ID 2.0000 mm, 6 notches, part length 22.4300 mm incl. clamp 10.0000 mm)
(frame: X from the distal tip towards the base, Y from the beam-side wall, wire-side wall at Y 2.3000)
(kerf radius 0.1450 = wire radius + spark gap, notch-bottom corner radius 0.1450)
(coordinates are the wire centre, no G41/G42)
(start point in the air above the first notch: no start hole)
(dialect iso)
G90 G21
G92 X1.8450 Y3.8000
(lead-in)
G01 X1.8450 Y2.8000
(notch 1: X 1.7000 to 2.8100 from the tip, opening 1.1100, depth 2.1500)
G01 X1.8450 Y0.2950
G01 X2.6650 Y0.2950
G01 X2.6650 Y2.8000
(air move)
G00 X3.6250 Y2.8000
(notch 2: X 3.4800 to 4.6600 from the tip, opening 1.1800, depth 2.1500)
G01 X3.6250 Y0.2950
G01 X4.5150 Y0.2950
G01 X4.5150 Y2.8000
(air move)
G00 X5.4950 Y2.8000
(notch 3: X 5.3500 to 6.5300 from the tip, opening 1.1800, depth 2.1600)
G01 X5.4950 Y0.2850
G01 X6.3850 Y0.2850
G01 X6.3850 Y2.8000
(air move)
G00 X7.4350 Y2.8000
(notch 4: X 7.2900 to 8.5700 from the tip, opening 1.2800, depth 2.1300)
G01 X7.4350 Y0.3150
G01 X8.4250 Y0.3150
G01 X8.4250 Y2.8000
(air move)
G00 X9.4050 Y2.8000
(notch 5: X 9.2600 to 10.4600 from the tip, opening 1.2000, depth 2.1300)
G01 X9.4050 Y0.3150
G01 X10.3150 Y0.3150
G01 X10.3150 Y2.8000
(air move)
G00 X11.3650 Y2.8000
(notch 6: X 11.2200 to 12.4300 from the tip, opening 1.2100, depth 2.0300)
G01 X11.3650 Y0.4150
G01 X12.2850 Y0.4150
G01 X12.2850 Y2.8000
(lead-out)
G01 X12.2850 Y3.8000
M02
