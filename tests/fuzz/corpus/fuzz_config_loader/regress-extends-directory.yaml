extends: /tmp
