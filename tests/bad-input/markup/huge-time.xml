<MOVEMENT channel="emotion" time="1e7" duration="1" masseter="0.5"/>
