(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=path)
(design sample-4 from sample-4.toml, geometry id adda1cc8e59240de)
(tube OD 2.3000 ID 2.0000 mm, 6 notches, part length 23.0100 mm incl. clamp 10.0000 mm)
(frame: X from the distal tip towards the base, Y from the beam-side wall, wire-side wall at Y 2.3000)
(kerf radius 0.1450 = wire radius + spark gap, notch-bottom corner radius 0.1450)
(coordinates are the wire centre, no G41/G42)
(start point in the air above the first notch: no start hole)
(dialect iso)
G90 G21
G92 X2.3050 Y3.8000
(lead-in)
G01 X2.3050 Y2.8000
(notch 1: X 2.1600 to 3.4000 from the tip, opening 1.2400, depth 2.2500)
G01 X2.3050 Y0.1950
G01 X3.2550 Y0.1950
G01 X3.2550 Y2.8000
(air move)
G00 X4.2850 Y2.8000
(notch 2: X 4.1400 to 5.3300 from the tip, opening 1.1900, depth 2.1300)
G01 X4.2850 Y0.3150
G01 X5.1850 Y0.3150
G01 X5.1850 Y2.8000
(air move)
G00 X6.2050 Y2.8000
(notch 3: X 6.0600 to 7.3000 from the tip, opening 1.2400, depth 2.0500)
G01 X6.2050 Y0.3950
G01 X7.1550 Y0.3950
G01 X7.1550 Y2.8000
(air move)
G00 X8.1450 Y2.8000
(notch 4: X 8.0000 to 9.2000 from the tip, opening 1.2000, depth 2.0100)
G01 X8.1450 Y0.4350
G01 X9.0550 Y0.4350
G01 X9.0550 Y2.8000
(air move)
G00 X10.1250 Y2.8000
(notch 5: X 9.9800 to 11.1500 from the tip, opening 1.1700, depth 1.8900)
G01 X10.1250 Y0.5550
G01 X11.0050 Y0.5550
G01 X11.0050 Y2.8000
(air move)
G00 X12.0350 Y2.8000
(notch 6: X 11.8900 to 13.0100 from the tip, opening 1.1200, depth 1.8600)
G01 X12.0350 Y0.5850
G01 X12.8650 Y0.5850
G01 X12.8650 Y2.8000
(lead-out)
G01 X12.8650 Y3.8000
M02
