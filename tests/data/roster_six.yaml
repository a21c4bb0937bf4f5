# Six simulated robots from a roster; robot4 and robot5 run "on" the machine lab_pc, which is
# this computer (127.0.0.1), so roslaunch's <machine> path is exercised without ssh.
robots:
  - {name: alpha, tag_id: 10, address: 192.168.1.10}
  - {name: bravo, tag_id: 11, address: 192.168.1.11}
  - {name: charlie, tag_id: 12, address: 192.168.1.12, port: 1000}
  - {name: delta, tag_id: 13, address: 192.168.1.13, heading_offset_deg: 90}
  - {name: echo, tag_id: 14, address: 192.168.1.14, machine: lab_pc}
  - {name: foxtrot, tag_id: 15, address: epuck-15.local, machine: lab_pc}
tag_size: 0.04
tag_height: 0.05
machines:
  - {name: lab_pc, address: 127.0.0.1}
