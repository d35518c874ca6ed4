# Keep-out volumes of an example cell (lite6 scene --help): mm and degrees, base frame.
margin: 10
objects:
  table:   {box: {center: [0, 0, -20], size: [1200, 1200, 40]}}
  post:    {cylinder: {center: [250, 250, 0], radius: 40, height: 600}}
  lamp:    {sphere: {center: [0, -300, 400], radius: 60}}
  fixture: {box: {center: [300, -150, 50], size: [80, 80, 100], yaw: 30}, allow: tool}
