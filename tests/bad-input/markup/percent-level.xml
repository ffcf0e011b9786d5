<MOVEMENT channel="emotion" time="0" duration="1" zygomatic_major="60%"/>
