<MOVEMENT channel="emotion" time="0" duration="1"><BLINK time="0.5"/></MOVEMENT>
