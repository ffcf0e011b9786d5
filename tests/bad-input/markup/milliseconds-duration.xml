<MOVEMENT channel="emotion" time="1500" duration="2000" zygomatic_major="0.5"/>
