<PHONEME time="0" rhubarb="lowercase-shape.json"/>
