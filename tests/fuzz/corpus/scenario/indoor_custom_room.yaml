# A hand-made indoor map: walls as segments, a pillar as a polygon, explicit homes and the
# leader path as waypoints (n, e in m; indoors is 2D).
name: indoor_custom_room
mode: indoor
duration: 60
agents:
  list:
    - {id: 1, home: [0.5, 0.5]}
    - {id: 2, home: [0.5, 1.0]}
    - {id: 3, home: [1.0, 0.5]}
    - {id: 4, home: [1.0, 1.0]}
leader: 4
waypoints:
  - [2.0, 1.0]
  - [4.0, 1.0]
  - [6.0, 1.5]
map:
  segments:
    - [0, 0, 8, 0]
    - [0, 3, 8, 3]
    - [0, 0, 0, 3]
  polygons:
    - [[3.0, 2.0], [3.5, 2.0], [3.5, 2.5], [3.0, 2.5]]
