{hull: {backend: qhull}, planner: {min_point_height_m: -.inf}, weights: {area: 2.5e0}}
