<MOVEMENT channel="emotion" time="1" duration="-1" masseter="0.5"/>
