<PHONEME time="0" rhubarb="string-time.json"/>
