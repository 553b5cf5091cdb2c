# nfq's targets maximise over every action; PST forbids masked ones.
experiment: {name: bad}
environment: {type: pst, agents: 2}
algorithm: {type: nfq}
