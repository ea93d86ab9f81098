# A pose wiredxceptionE.u_c
  , robot.pose -> cbf.pose, cbf.obstazzzzzzzz-wc c.yles
