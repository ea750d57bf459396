robot: ~
trajectory: ~
controller: ~
limits: ~
initial: ~
