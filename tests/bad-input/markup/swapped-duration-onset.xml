<MOVEMENT channel="emotion" time="0" duration="0.4" onset="2" zygomatic_major="0.5"/>
