workcell: {arm: [unclosed
