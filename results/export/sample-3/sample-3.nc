(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=path)
(design sample-3 from sample-3.toml, geometry id 7234a728ea6ae5e4)
(tube OD 2.3000 ID 2.0000 mm, 6 notches, part length 22.5000 mm incl. clamp 10.0000 mm)
(frame: X from the distal tip towards the base, Y from the beam-side wall, wire-side wall at Y 2.3000)
(kerf radius 0.1450 = wire radius + spark gap, notch-bottom corner radius 0.1450)
(coordinates are the wire centre, no G41/G42)
(start point in the air above the first notch: no start hole)
(dialect iso)
G90 G21
G92 X2.0150 Y3.8000
(lead-in)
G01 X2.0150 Y2.8000
(notch 1: X 1.8700 to 2.9300 from the tip, opening 1.0600, depth 1.9400)
G01 X2.0150 Y0.5050
G01 X2.7850 Y0.5050
G01 X2.7850 Y2.8000
(air move)
G00 X3.8350 Y2.8000
(notch 2: X 3.6900 to 4.7600 from the tip, opening 1.0700, depth 2.0200)
G01 X3.8350 Y0.4250
G01 X4.6150 Y0.4250
G01 X4.6150 Y2.8000
(air move)
G00 X5.6250 Y2.8000
(notch 3: X 5.4800 to 6.6900 from the tip, opening 1.2100, depth 2.0500)
G01 X5.6250 Y0.3950
G01 X6.5450 Y0.3950
G01 X6.5450 Y2.8000
(air move)
G00 X7.5750 Y2.8000
(notch 4: X 7.4300 to 8.5700 from the tip, opening 1.1400, depth 2.0800)
G01 X7.5750 Y0.3650
G01 X8.4250 Y0.3650
G01 X8.4250 Y2.8000
(air move)
G00 X9.4250 Y2.8000
(notch 5: X 9.2800 to 10.5100 from the tip, opening 1.2300, depth 2.1200)
G01 X9.4250 Y0.3250
G01 X10.3650 Y0.3250
G01 X10.3650 Y2.8000
(air move)
G00 X11.4150 Y2.8000
(notch 6: X 11.2700 to 12.5000 from the tip, opening 1.2300, depth 2.1400)
G01 X11.4150 Y0.3050
G01 X12.3550 Y0.3050
G01 X12.3550 Y2.8000
(lead-out)
G01 X12.3550 Y3.8000
M02
