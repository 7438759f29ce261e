(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=path)
(design sample-1 from sample-1.toml, geometry id 64f97c2a40e274b1)
(tube OD 2.3000 ID 1.8000 mm, 6 notches, part length 23.4400 mm incl. clamp 10.0000 mm)
(frame: X from the distal tip towards the base, Y from the beam-side wall, wire-side wall at Y 2.3000)
(kerf radius 0.1450 = wire radius + spark gap, notch-bottom corner radius 0.1450)
(coordinates are the wire centre, no G41/G42)
(start point in the air above the first notch: no start hole)
(dialect iso)
G90 G21
G92 X2.3350 Y3.8000
(lead-in)
G01 X2.3350 Y2.8000
(notch 1: X 2.1900 to 3.3300 from the tip, opening 1.1400, depth 2.1400)
G01 X2.3350 Y0.3050
G01 X3.1850 Y0.3050
G01 X3.1850 Y2.8000
(air move)
G00 X4.2450 Y2.8000
(notch 2: X 4.1000 to 5.2400 from the tip, opening 1.1400, depth 2.1400)
G01 X4.2450 Y0.3050
G01 X5.0950 Y0.3050
G01 X5.0950 Y2.8000
(air move)
G00 X6.1350 Y2.8000
(notch 3: X 5.9900 to 7.1600 from the tip, opening 1.1700, depth 2.1400)
G01 X6.1350 Y0.3050
G01 X7.0150 Y0.3050
G01 X7.0150 Y2.8000
(air move)
G00 X8.0950 Y2.8000
(notch 4: X 7.9500 to 9.2500 from the tip, opening 1.3000, depth 2.1500)
G01 X8.0950 Y0.2950
G01 X9.1050 Y0.2950
G01 X9.1050 Y2.8000
(air move)
G00 X10.1650 Y2.8000
(notch 5: X 10.0200 to 11.3100 from the tip, opening 1.2900, depth 2.0800)
G01 X10.1650 Y0.3650
G01 X11.1650 Y0.3650
G01 X11.1650 Y2.8000
(air move)
G00 X12.2650 Y2.8000
(notch 6: X 12.1200 to 13.4400 from the tip, opening 1.3200, depth 1.9700)
G01 X12.2650 Y0.4750
G01 X13.2950 Y0.4750
G01 X13.2950 Y2.8000
(lead-out)
G01 X13.2950 Y3.8000
M02
