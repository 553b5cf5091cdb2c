environment: {type: blocksworld, blocks: 1}
algorithm: {type: value_iteration}
