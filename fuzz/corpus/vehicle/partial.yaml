defaults: thor
width: 3.0
