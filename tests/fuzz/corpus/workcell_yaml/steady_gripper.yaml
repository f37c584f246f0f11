workcell: {clock: steady, gripper: {backend: kinematic}}
