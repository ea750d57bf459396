name: "never closed
robot: {}
