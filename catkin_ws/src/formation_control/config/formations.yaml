# Named formations: slots for roles 1..n-1 in role order, relative to the leader (role 0):
# l = distance [m], phi_deg = bearing from the leader's heading [deg] (thesis eq. 3.6).
rhombus:        # S4 / thesis chapter 4: rhombus of side 1 m
  slots:
    - {l: 1.0, phi_deg: 135}
    - {l: 1.0, phi_deg: 195}
    - {l: 1.0, phi_deg: 255}
triangle_s3_4:  # S3-4: 3 robots, periodic switch
  slots:
    - {l: 0.7, phi_deg: 210}
    - {l: 0.7, phi_deg: 150}
arc_s3_5:       # S3-5: 4 robots, periodic switch on a line
  slots:
    - {l: 0.6, phi_deg: 210}
    - {l: 0.6, phi_deg: 180}
    - {l: 0.6, phi_deg: 150}
square_epuck:   # E3-2 / E4: 4 e-puck2 on a square of side 0.15 m
  slots:
    - {l: 0.15, phi_deg: 270}
    - {l: 0.212, phi_deg: 225}
    - {l: 0.15, phi_deg: 180}
v6:             # 7 robots (generic): a V of two arms of three behind the leader, 1 m apart
  slots:
    - {l: 1.0, phi_deg: 135}
    - {l: 1.0, phi_deg: 225}
    - {l: 2.0, phi_deg: 135}
    - {l: 2.0, phi_deg: 225}
    - {l: 3.0, phi_deg: 135}
    - {l: 3.0, phi_deg: 225}
chevron7:       # 8 robots (generic): the V of v6 and one in its middle, 2 m behind the leader
  slots:
    - {l: 1.0, phi_deg: 135}
    - {l: 1.0, phi_deg: 225}
    - {l: 2.0, phi_deg: 135}
    - {l: 2.0, phi_deg: 225}
    - {l: 3.0, phi_deg: 135}
    - {l: 3.0, phi_deg: 225}
    - {l: 2.0, phi_deg: 180}
