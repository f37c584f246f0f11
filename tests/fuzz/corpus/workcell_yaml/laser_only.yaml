workcell: {laser: {backend: static}}
