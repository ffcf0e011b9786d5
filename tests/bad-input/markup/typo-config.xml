<CONFIG tickhz="50"/>
<BLINK time="0.5"/>
