<MOVEMENT channel="emotion" time="0" duraton="1" zygomatic_major="0.5"/>
