workcell: {arm: {backend: kinematic, params: {? [a]: 1}}}
