<PHONEME time="0" rhubarb="unclosed-string.json"/>
