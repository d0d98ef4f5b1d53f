# /etc/floorcast/robot.yaml: what floorcast.service runs. `floorcast service` turns these keys
# into the options of `floorcast run` (docs/deployment.md#etcfloorcastrobotyaml lists them all).
# After an edit:  floorcast service --dry-run   (checks it, prints the command line)
#                 systemctl restart floorcast
bundle: /var/lib/floorcast/bundles/current   # where `make deploy ROBOT=user@host` puts the maps
roomba: /dev/roomba                          # named by /lib/udev/rules.d/60-floorcast.rules
lidar: serial:/dev/rplidar                   # or udp://0.0.0.0:5600 from lidar-bridge elsewhere
start:
  mode: resume   # from the state file; the first time (no state file yet): global in module
  module: 0
state: /var/lib/floorcast/state.txt
events: /var/lib/floorcast/events.csv
console:
  address: 127.0.0.1:8080                    # loopback: reach it with ssh -L 8080:127.0.0.1:8080
mcl_config: /usr/share/floorcast/config/roomba.yaml
