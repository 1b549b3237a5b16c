gains_file: /dev/zero
