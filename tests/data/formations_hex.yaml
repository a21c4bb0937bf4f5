# A user formations file: a column of five followers behind the leader.
column:
  slots:
    - {l: 0.6, phi_deg: 180}
    - {l: 1.2, phi_deg: 180}
    - {l: 1.8, phi_deg: 180}
    - {l: 2.4, phi_deg: 180}
    - {l: 3.0, phi_deg: 180}
